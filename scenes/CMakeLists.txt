add_library(tessera_scenes INTERFACE)
