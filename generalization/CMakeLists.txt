# cw::generalization: map data in, generalized LOA city out. Never includes GL.
# CGAL, Clipper, GDAL/PROJ, osmium, citygml, assimp, tinygltf, stb and cairo stay private to src/.
# cw::materials is private too: the exports load and compose the maps of LOA 0's look, but the
# public headers only forward-declare its types (export.h), so a consumer that exports no look
# never sees it.
cw_add_module(generalization
  SOURCES
    # --- common (lead) ---
    src/CrsTransform.cpp
    src/ClipperConvert.cpp
    src/cutIntoTiles.cpp
    src/polygon.cpp
    src/FootprintNeighbours.cpp
    # --- geometry kernel: boxes, predicates, the uniform grid (header-only but the exact fallback) ---
    src/geometry/predicates.cpp
    # --- import (helper: import) ---
    src/import/importInputs.cpp
    src/import/OsmReader.cpp
    src/import/Coastline.cpp
    src/import/GdalReader.cpp
    src/import/CityGmlReader.cpp
    src/import/CadManifest.cpp
    src/import/CadManifestReader.cpp
    src/import/CadScene.cpp
    src/import/cadMeshes.cpp
    src/import/heights.cpp
    # --- synthetic city ---
    src/synthetic/generateSyntheticCity.cpp
    src/synthetic/buildSkeleton.cpp
    src/synthetic/buildWater.cpp
    src/synthetic/buildStreetGrids.cpp
    src/synthetic/emitStreets.cpp
    src/synthetic/streetNames.cpp
    src/synthetic/footprintShapes.cpp
    src/synthetic/placeFootprints.cpp
    src/synthetic/placeRows.cpp
    src/synthetic/fillBlocks.cpp
    src/synthetic/placeLandmarks.cpp
    src/synthetic/assignHeights.cpp
    # --- generalization core (helper: core) ---
    src/core/generalize.cpp
    src/core/loaBlocks.cpp
    src/core/prepareInputs.cpp
    src/core/RoadArrangement.cpp
    src/core/blocks.cpp
    src/core/hierarchy.cpp
    src/core/landmarks.cpp
    src/core/geometry.cpp
    # --- salience: what makes a building a landmark (visual, semantic, structural) ---
    src/salience/SalienceWeights.cpp
    src/salience/computeSalience.cpp
    src/salience/structuralSalience.cpp
    # --- meshes and exports (helper: output) ---
    src/output/bake.cpp
    src/output/roofs.cpp
    src/output/facades.cpp
    src/output/PolygonTriangulation.cpp
    src/output/writeGeoJson.cpp
    src/output/writeGlb.cpp
    src/output/writeTexturedLoa0.cpp
    src/output/FacadeTiles.cpp
    src/output/FacadeComposites.cpp
    src/output/encodePng.cpp
    src/output/writePreviewPngs.cpp
    # --- repair ---
    src/repair/SegmentGraph.cpp
    src/repair/PlanarFaces.cpp
    src/repair/repairFootprints.cpp
    src/repair/repairStreets.cpp
    src/repair/readManualJoins.cpp
    src/repair/lineData.cpp
    # --- terrain ---
    src/terrain/DemRaster.cpp
    src/terrain/PolygonIndex.cpp
    src/terrain/buildTerrain.cpp
    src/terrain/buildWatertightMesh.cpp
    src/terrain/checkClosedMesh.cpp
    src/terrain/writeClosedMesh.cpp
  PUBLIC_DEPS cw::core glm::glm
  PRECOMPILED_HEADERS
  PRIVATE_DEPS
    cw::materials CGAL::CGAL PkgConfig::CLIPPER GDAL::GDAL PROJ::proj cw_osmium citygml assimp::assimp
    TinyGLTF::TinyGLTF PkgConfig::STB PkgConfig::CAIRO nlohmann_json::nlohmann_json Threads::Threads
)
