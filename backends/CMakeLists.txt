# backends: the Bézier Guarding pipeline, generic over the backend concept
# (backend_concept.hpp). One header per step / construction; the CGAL-heavy
# triangulation and the two explicit instantiations live in .cpp files.
add_library(bguard_backends STATIC variant.cpp exact_combination.cpp pipeline_types.cpp predicates.cpp float_fallback.cpp rounded_sub_curves.cpp stats_json.cpp domain_sides.cpp triangulate_domain.cpp pipeline.cpp)
target_link_libraries(bguard_backends PUBLIC bguard_core CGAL::CGAL Boost::boost)
# The det J bound (BG App. A.1) that the float backend's last resort and the
# App. A placements use (float_fallback.hpp) is the library the verifier
# also builds on (bguard_jacobian), not the verifier itself; verify/ stays
# independent of backends/.
target_link_libraries(bguard_backends PRIVATE bguard_jacobian)
