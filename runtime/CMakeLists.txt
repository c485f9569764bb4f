# runtime/: memory-map an archive and ray-cast it. Never links CGAL, Embree or OpenMesh.
find_package(Vulkan REQUIRED COMPONENTS glslc)
find_package(OpenEXR REQUIRED)
find_package(PNG REQUIRED)

cylacc_library(cylacc_runtime . DEPS cylacc_format cylacc_shaders Vulkan::Vulkan OpenEXR::OpenEXR PNG::PNG)
cylacc_tool(cylacc-render tools/cylacc_render.cpp cylacc_runtime)
