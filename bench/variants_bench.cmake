target_link_libraries(${name} PRIVATE rprime::core rprime::panic_host)
target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
