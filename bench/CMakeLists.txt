find_package(benchmark REQUIRED)
add_executable(cleave_bench kernels.cpp)
target_link_libraries(cleave_bench PRIVATE cleave_objects benchmark::benchmark)
