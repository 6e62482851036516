target_link_libraries(${name} PRIVATE rprime::sim rprime::sim_view)
