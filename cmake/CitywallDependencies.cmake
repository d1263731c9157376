# Every dependency is a Debian bookworm package; `./run` installs them (see the list there).
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(CGAL REQUIRED)
find_package(GDAL REQUIRED)
find_package(PROJ REQUIRED CONFIG)
find_package(assimp REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(citygml REQUIRED)
find_package(ZLIB REQUIRED)
find_package(BZip2 REQUIRED)
find_package(EXPAT REQUIRED)
find_package(GEOS REQUIRED)
pkg_check_modules(CLIPPER REQUIRED IMPORTED_TARGET polyclipping)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
# stb_image_write encodes the PNG textures a GLB embeds (Debian's libstb, which libtinygltf links too).
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
# The renderer: GLFW for windows and input, libepoxy as the GL loader (no init call, and it
# resolves core and extension entry points lazily for whichever context is current), OpenImageIO
# for the frames it writes and the golden images it compares.
find_package(glfw3 3.3 REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
# XTest: only the texture-pick test links it, to drive the window with real X events under Xvfb.
pkg_check_modules(XTST REQUIRED IMPORTED_TARGET xtst x11)
# Its CMake config insists on the command-line tools (openimageio-tools); pkg-config does not.
pkg_check_modules(OPENIMAGEIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_package(OpenGL REQUIRED COMPONENTS OpenGL)

# libosmium is header-only and ships no CMake config in Debian; this target carries what its
# readers need (zlib for PBF blobs, bzip2, expat for .osm XML, threads for its decoder pool).
find_path(OSMIUM_INCLUDE_DIR osmium/version.hpp REQUIRED)
add_library(cw_osmium INTERFACE)
target_include_directories(cw_osmium SYSTEM INTERFACE ${OSMIUM_INCLUDE_DIR})
target_link_libraries(cw_osmium INTERFACE ZLIB::ZLIB BZip2::BZip2 EXPAT::EXPAT Threads::Threads)

# Tracking: AprilTag 3 (libapriltag) detects the head tracker's tags; OpenCV reads the camera
# (VideoCapture: V4L2 devices, video files, image sequences) and solves the tag poses; hidapi's
# hidraw backend reads the SpaceMouse (its libusb backend needs the kernel driver detached, which
# takes the device away from every other program).
pkg_check_modules(APRILTAG REQUIRED IMPORTED_TARGET apriltag)
pkg_check_modules(HIDAPI REQUIRED IMPORTED_TARGET hidapi-hidraw)
# libusb only for its hot-plug notifications, which wake the SpaceMouse driver when a device is
# plugged in or pulled (tracking/src/UsbHotplug.cpp); it never opens a device.
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)
# The texture graph's merge registers views with ECC (video).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d video)
# clang's libFuzzer builds the protocol parsers' fuzz targets when clang++ is there (ctest runs
# each for a few seconds); without it they are left out and say so.
find_program(CW_CLANGXX NAMES clang++-14 clang++)

# Calibration: Ceres for the bundle adjustments (robust losses, automatic derivatives).
find_package(Ceres REQUIRED)
# OpenMPI (Debian's libopenmpi-dev) for cluster walls (`view --cluster`, app/src/ClusterLink.h).
find_package(MPI REQUIRED COMPONENTS C)
