# Results to words: text, JSON, JUnit and the HTML report.
servoscope_stage(report
  SOURCES report_text.cpp report_json.cpp report_junit.cpp report_html.cpp
  LINKS servoscope_plot servoscope_check servoscope_base)
target_link_libraries(servoscope_report PRIVATE nlohmann_json::nlohmann_json)
