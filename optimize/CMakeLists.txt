# optimize: mesh optimisation that keeps every certificate (issue 12; BG 2020
# Sec. 4, App. A-C). Ceres (Debian libceres-dev) solves the geometric problem;
# every accepted state is certified by the verifier's det J bound
# (bguard_jacobian), never by the verifier's verdict. OpenMesh (Debian
# libopenmesh-dev) holds the half-edge mesh of the combinatorial phase (Sec. 4.2).
find_package(Ceres REQUIRED)
find_package(OpenMesh REQUIRED CONFIG)  # CONFIG: CGAL puts its own FindOpenMesh on the module path
add_library(bguard_optimize STATIC quadrature.cpp conformal_energy.cpp curve_pieces.cpp mesh_model.cpp enclosure_net.cpp certify.cpp
  geometric_ceres.cpp newton_majorization.cpp half_edge_mesh.cpp element_nets.cpp split_edge.cpp collapse_edge.cpp
  flip_edge.cpp gradation.cpp combinatorial.cpp optimize.cpp)
target_link_libraries(bguard_optimize PUBLIC bguard_core bguard_jacobian OpenMeshCore PRIVATE bguard_verify Ceres::ceres
  nlohmann_json::nlohmann_json)
# The stage after step (5) for `bguard mesh --optimize` and the bench worker
# (needs only the pipeline's result types).
add_library(bguard_optimize_stage STATIC pipeline_stage.cpp)
target_link_libraries(bguard_optimize_stage PUBLIC bguard_optimize bguard_backends)
