target_link_libraries(${name} PRIVATE rprime::sim)
