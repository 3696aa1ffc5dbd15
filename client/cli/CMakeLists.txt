add_executable(exomap main.cc session_output.cc merge_progress.cc eval_command.cc plan_command.cc
  localize_command.cc cli_errors.cc
  export_elevation_command.cc export_graph_command.cc version_commands.cc import_command.cc)
target_link_libraries(exomap PRIVATE exomap_client exomap_import CLI11::CLI11)
target_compile_definitions(exomap PRIVATE EXOMAP_VERSION="${PROJECT_VERSION}")
