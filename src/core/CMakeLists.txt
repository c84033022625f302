maglev_layer(core EXTERNAL Eigen3::Eigen nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)
