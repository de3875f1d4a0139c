# Results to words: text, JSON, JUnit and the HTML report.
servoscope_stage(report
  SOURCES format.cpp text.cpp json.cpp junit.cpp html.cpp html_page.cpp
  LINKS servoscope_plot servoscope_check servoscope_base)
target_link_libraries(servoscope_report PRIVATE nlohmann_json::nlohmann_json)
