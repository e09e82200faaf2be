# clean: bguard clean, the certified clean-up of messy curve input (one step per header, clean/clean.hpp).
add_library(bguard_clean STATIC work.cpp curve_ops.cpp approximate_rational.cpp degenerate_curves.cpp duplicates.cpp intersections.cpp
  zero_angles.cpp fill_union.cpp double_coordinates.cpp clean.cpp)
target_link_libraries(bguard_clean PUBLIC bguard_core)
