# The hardware abstraction: one small interface per device. Headers only, and
# they depend on nothing.
add_library(korevo_hal INTERFACE)
target_include_directories(korevo_hal INTERFACE include)
