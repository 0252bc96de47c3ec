add_executable(trajmicro main.cpp)
target_link_libraries(trajmicro PRIVATE trajmicro_host nlohmann_json::nlohmann_json CLI11::CLI11)
target_compile_features(trajmicro PRIVATE cxx_std_20)
