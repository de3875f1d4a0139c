# Plots: what they draw gathered while a capture streams (reduced), and the
# gnuplot writer (through gnuplot-iostream, which needs Boost).
servoscope_stage(plot SOURCES plot_data.cpp plot.cpp file_plots.cpp gnuplot_script.cpp
          timeline.cpp histogram.cpp period.cpp lattice.cpp zoom.cpp horn.cpp path.cpp overlay.cpp goal_plot.cpp LINKS servoscope_check servoscope_horn servoscope_read servoscope_base)
target_link_libraries(servoscope_plot PRIVATE Boost::iostreams Boost::system Boost::filesystem)
