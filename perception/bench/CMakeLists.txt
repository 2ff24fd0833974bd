add_executable(mosd_report mosd_report.cpp)
target_link_libraries(mosd_report PRIVATE scenekb::perception scenekb_warnings)
