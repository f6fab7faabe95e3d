add_library(tessera_passes INTERFACE)
