# runtime/: memory-map an archive and ray-cast it. Never links CGAL, Embree or OpenMesh.
#   vulkan/  the thin Vulkan layer: instance and device, buffers and uploads, compute kernels
#            (the buffers lay out their address tables with format/geometry/gpu_shared.h)
#   image/   images and their writers (EXR, PNG), the PNG's colour legend (FreeType), the SVG plot
#   render/  camera, transfer functions, the CPU and GPU renderers, one render and the sweep
#   probe/   CPU point location and field probes at given points (cylacc-probe, Python probe)
find_package(Vulkan REQUIRED COMPONENTS glslc)
find_package(OpenEXR REQUIRED)
find_package(PNG REQUIRED)
find_package(Freetype REQUIRED)

cylacc_library(cylacc_vulkan vulkan DEPS cylacc_geometry Vulkan::Vulkan)
cylacc_library(cylacc_image  image  DEPS cylacc_common OpenEXR::OpenEXR PNG::PNG Freetype::Freetype)
cylacc_library(cylacc_render render DEPS cylacc_archive cylacc_vulkan cylacc_image cylacc_shaders)

add_library(cylacc_runtime INTERFACE)
target_link_libraries(cylacc_runtime INTERFACE cylacc_render)

cylacc_tool(cylacc-render tools/cylacc_render.cpp cylacc_runtime)

# probe/: CPU point location and field probes, for cylacc-probe and the Python module; the format
# library alone, no device.
cylacc_library(cylacc_probe probe DEPS cylacc_archive)
cylacc_tool(cylacc-probe tools/cylacc_probe.cpp cylacc_probe)
