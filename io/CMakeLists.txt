# io: exports of bguard meshes to other tools' formats (bguard export) and the gmsh MSH reader (bguard verify MESH.msh).
add_library(bguard_io STATIC node_layout.cpp export_common.cpp lagrange_nodes.cpp export_msh.cpp export_vtu.cpp
  export_svg.cpp import_msh.cpp)
target_link_libraries(bguard_io PUBLIC bguard_core)
