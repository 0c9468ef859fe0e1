# Scripted tests (shell, Node.js, Python) run by ctest. Included by tests/CMakeLists.txt.
# One block per module, each clearly marked; add new blocks below the existing ones.

# --- export: files checked by the ecosystem's own tools ---
# export_fixtures writes every kind of file isokit exports (plus what each should contain); the
# Node scripts in tests/js check them with the Khronos glTF-Validator, Google's draco3d decoder and
# three.js in headless Chromium. The npm packages come from tests/js/package-lock.json, installed
# by `scripts/setup.sh --test` (npm ci); nothing is fetched at run time. Without them the scripts
# exit 77 and ctest reports the tests as skipped.
add_executable(export_fixtures ${CMAKE_CURRENT_SOURCE_DIR}/export/tools/export_fixtures.cpp)
target_link_libraries(export_fixtures PRIVATE isokit::export isokit::surface isokit::samples nlohmann_json::nlohmann_json)
target_compile_definitions(export_fixtures PRIVATE ISOKIT_BINARY_DIR="${PROJECT_BINARY_DIR}")
set(ISOKIT_EXPORT_FIXTURES ${CMAKE_CURRENT_BINARY_DIR}/export-fixtures)
add_test(NAME "export: write fixtures" COMMAND export_fixtures ${ISOKIT_EXPORT_FIXTURES})
set_tests_properties("export: write fixtures" PROPERTIES FIXTURES_SETUP isokit_export_files TIMEOUT 300)

find_program(ISOKIT_NODE node)
set(ISOKIT_JS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/js)
if(ISOKIT_NODE)
  foreach(_check IN ITEMS validate draco_decode three_load)
    add_test(NAME "export: ${_check}" COMMAND ${ISOKIT_NODE} ${ISOKIT_JS_DIR}/${_check}.mjs ${ISOKIT_EXPORT_FIXTURES})
    set_tests_properties("export: ${_check}" PROPERTIES FIXTURES_REQUIRED isokit_export_files
      SKIP_RETURN_CODE 77 TIMEOUT 300)
  endforeach()
endif()

# Exactly one tinygltf implementation in the test binary that compiles it (see tests/CMakeLists.txt):
# no libdraco.so / libtinygltf.so, one definition of a tinygltf function; and none in the product.
add_test(NAME "export: one tinygltf" COMMAND sh -c
  "! readelf -d \"$0\" | grep -E 'libdraco|libtinygltf' && test \"$(nm -C \"$0\" | grep -c ' T tinygltf::TinyGLTF::LoadBinaryFromMemory')\" = 1 && test \"$(nm -C \"$1\" | grep -c 'tinygltf::')\" = 0"
  $<TARGET_FILE:test_export> $<TARGET_FILE:isokit>)
# --- end export ---

# --- renderer: isokit render / compare end to end, the report in headless Chromium ---
# cli_render.sh renders volumes, mesh and point files and checks the usage and data errors.
# "render: compare report" writes a small torus comparison that compare_report.mjs opens in
# headless Chromium (playwright-core from tests/js, file:// only, any network request fails the
# test): a screenshot is taken and every <img> must have loaded (naturalWidth > 0).
add_test(NAME "render: cli" COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/render/cli_render.sh $<TARGET_FILE:isokit>
  ${CMAKE_CURRENT_BINARY_DIR}/render-cli)
set_tests_properties("render: cli" PROPERTIES TIMEOUT 300)
# cli_render_baked.sh bakes the torus and checks what render and compare --baked show of it.
add_test(NAME "render: baked glTF" COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/render/cli_render_baked.sh
  $<TARGET_FILE:isokit> ${CMAKE_CURRENT_BINARY_DIR}/render-baked)
set_tests_properties("render: baked glTF" PROPERTIES TIMEOUT 300)
set(ISOKIT_COMPARE_DIR ${CMAKE_CURRENT_BINARY_DIR}/compare-report)
add_test(NAME "render: compare report" COMMAND $<TARGET_FILE:isokit> compare sample:torus:64x64x32
  --filters central,goss:4,goss:8 --size 240x240 -o ${ISOKIT_COMPARE_DIR} --quiet)
set_tests_properties("render: compare report" PROPERTIES FIXTURES_SETUP isokit_compare_report TIMEOUT 300)
find_program(ISOKIT_NODE node)
if(ISOKIT_NODE)
  add_test(NAME "render: report in chromium" COMMAND ${ISOKIT_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/js/compare_report.mjs
    ${ISOKIT_COMPARE_DIR})
  set_tests_properties("render: report in chromium" PROPERTIES FIXTURES_REQUIRED isokit_compare_report
    SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
# --- end renderer ---

# --- install: the package and the README's usage as a newcomer meets them ---
# "install: to a prefix" runs cmake --install into a scratch prefix (so it needs the whole build);
# a separate project (examples/) is then built against that installed package only, and every
# command of README's Usage section runs with the installed isokit on PATH.
set(ISOKIT_INSTALL_PREFIX ${CMAKE_CURRENT_BINARY_DIR}/install-prefix)
add_test(NAME "install: to a prefix" COMMAND sh -c "rm -rf \"$0\" && \"$1\" --install \"$2\" --prefix \"$0\""
  ${ISOKIT_INSTALL_PREFIX} ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR})
set_tests_properties("install: to a prefix" PROPERTIES FIXTURES_SETUP isokit_installed LABELS install TIMEOUT 300)
add_test(NAME "install: example against the package" COMMAND sh
  ${CMAKE_CURRENT_SOURCE_DIR}/install/example_against_package.sh ${PROJECT_SOURCE_DIR} ${ISOKIT_INSTALL_PREFIX}
  ${CMAKE_CURRENT_BINARY_DIR}/install-example ${CMAKE_CXX_COMPILER})
set_tests_properties("install: example against the package" PROPERTIES FIXTURES_REQUIRED isokit_installed
  LABELS install TIMEOUT 600)
add_test(NAME "install: README usage" COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install/readme_usage.sh
  ${PROJECT_SOURCE_DIR} ${ISOKIT_INSTALL_PREFIX} ${CMAKE_CURRENT_BINARY_DIR}/readme-usage)
set_tests_properties("install: README usage" PROPERTIES FIXTURES_REQUIRED isokit_installed
  LABELS install TIMEOUT 900)
# --- end install ---
# --- world (io): world placement against the peers ---
# world_placement.py writes NIfTI (sform, qform with qfac; through nibabel), NRRD and MetaImage
# files with flipped, rotated and permuted frames and checks every vertex of `isokit extract`
# against nibabel's affine / the NRRD and ITK definitions, plus outward winding and a flipped
# file against its unflipped twin. Needs Debian's python3-nibabel (scripts/setup.sh --test);
# without it the script exits 77 and ctest reports the test as skipped.
find_program(ISOKIT_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(ISOKIT_SYSTEM_PYTHON)
  add_test(NAME "world: placement against nibabel, NRRD and ITK" COMMAND ${ISOKIT_SYSTEM_PYTHON}
    ${CMAKE_CURRENT_SOURCE_DIR}/io/world_placement.py $<TARGET_FILE:isokit> ${CMAKE_CURRENT_BINARY_DIR}/world-placement)
  set_tests_properties("world: placement against nibabel, NRRD and ITK" PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
# --- end world ---
# --- scene (export): Blender imports isokit's scenes upright at their real size ---
# tests/blender/import_scene.py imports export_fixtures' head-like scene (head.glb, head.gltf) in
# `blender -b` (Debian's blender, scripts/setup.sh --test) and checks bounds, height and facing.
# Without Blender the test is skipped, saying so.
find_program(ISOKIT_BLENDER blender)
# isokit_blender_test(NAME SCRIPT ARGS...): `blender -b` runs SCRIPT with ARGS after "--"; without
# Blender the test is skipped, saying how to get it.
function(isokit_blender_test name script)
  if(ISOKIT_BLENDER)
    add_test(NAME "${name}" COMMAND ${ISOKIT_BLENDER} -b --factory-startup --python-exit-code 1 --python ${script}
      -- ${ARGN})
  else()
    add_test(NAME "${name}" COMMAND sh -c
      "echo 'blender not found: install the Debian package blender (scripts/setup.sh --test)'; exit 77")
  endif()
  set_tests_properties("${name}" PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endfunction()
isokit_blender_test("scene: blender import" ${CMAKE_CURRENT_SOURCE_DIR}/blender/import_scene.py ${ISOKIT_EXPORT_FIXTURES})
set_tests_properties("scene: blender import" PROPERTIES FIXTURES_REQUIRED isokit_export_files)
# --- end scene ---
# --- bake (bake): MikkTSpace against the reference implementation ---
# tangent_fixtures writes meshes with isokit's tangents (a UV sphere with seams and degenerate pole
# triangles, an irregular mesh whose fans mix UV orientations, a mirrored grid, atlases of the torus
# and of Marschner-Lobb); mikktspace_compare.mjs recomputes them with the npm package `mikktspace`
# (the reference implementation in WebAssembly) and asserts >= 99.9 % of corners within 0.1 deg
# and the same w everywhere.
add_executable(tangent_fixtures ${CMAKE_CURRENT_SOURCE_DIR}/bake/tools/tangent_fixtures.cpp)
target_link_libraries(tangent_fixtures PRIVATE isokit::bake isokit::surface isokit::samples)
set(ISOKIT_TANGENT_FIXTURES ${CMAKE_CURRENT_BINARY_DIR}/tangent-fixtures)
add_test(NAME "bake: write tangent fixtures" COMMAND tangent_fixtures ${ISOKIT_TANGENT_FIXTURES})
set_tests_properties("bake: write tangent fixtures" PROPERTIES FIXTURES_SETUP isokit_tangent_files TIMEOUT 300)
find_program(ISOKIT_NODE node)
if(ISOKIT_NODE)
  add_test(NAME "bake: mikktspace matches the reference" COMMAND ${ISOKIT_NODE} ${ISOKIT_JS_DIR}/mikktspace_compare.mjs
    ${ISOKIT_TANGENT_FIXTURES})
  set_tests_properties("bake: mikktspace matches the reference" PROPERTIES FIXTURES_REQUIRED isokit_tangent_files
    SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()

# Files of `isokit bake` itself (tests/bake/bake_files.sh: GLB, .gltf + .png, Draco, meshopt, two
# iso values, an empty surface, and the fine mesh by `isokit extract`): the Khronos glTF-Validator
# must report 0 errors, warnings and infos on each; the real clients render the per-pixel shading
# normals of the fine mesh, of the baked file and of the baked file with its map turned off or its
# green channel flipped inside the client, under one camera.
set(ISOKIT_BAKED_FILES ${CMAKE_CURRENT_BINARY_DIR}/baked-files)
add_test(NAME "bake: write baked files" COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/bake/bake_files.sh
  $<TARGET_FILE:isokit> ${ISOKIT_BAKED_FILES})
set_tests_properties("bake: write baked files" PROPERTIES FIXTURES_SETUP isokit_baked_files TIMEOUT 300)
if(ISOKIT_NODE)
  add_test(NAME "bake: baked files pass the glTF-Validator" COMMAND ${ISOKIT_NODE} ${ISOKIT_JS_DIR}/validate.mjs
    ${ISOKIT_BAKED_FILES})
  set_tests_properties("bake: baked files pass the glTF-Validator" PROPERTIES FIXTURES_REQUIRED isokit_baked_files
    SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS validator)
  add_test(NAME "bake: normal map in three.js" COMMAND ${ISOKIT_NODE} ${ISOKIT_JS_DIR}/normal_map_three.mjs
    ${ISOKIT_BAKED_FILES})
  set_tests_properties("bake: normal map in three.js" PROPERTIES FIXTURES_REQUIRED isokit_baked_files
    SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS browser)
endif()
find_program(ISOKIT_BLENDER blender)
if(ISOKIT_BLENDER)
  add_test(NAME "bake: normal map in Blender" COMMAND ${ISOKIT_BLENDER} -b --factory-startup -noaudio
    --python ${CMAKE_CURRENT_SOURCE_DIR}/bake/blender_normal_pass.py -- ${ISOKIT_BAKED_FILES} 256)
  set_tests_properties("bake: normal map in Blender" PROPERTIES FIXTURES_REQUIRED isokit_baked_files
    TIMEOUT 300 LABELS blender)
endif()
# --- end bake ---
# --- head scan (export): a real MR head scan upright in Blender and three.js ---
# `isokit extract` of samples/data/MRbrain_lps.nhdr (the MRbrain scan with its anatomical frame,
# LPS, mm) to GLB; tests/blender/head_scan.py imports it in `blender -b` and checks that it stands
# on Blender's +Z facing -Y at its size in metres; tests/js/three_bounds.mjs checks that three.js
# gives the bounds the file declares, which Blender is held to as well; the glTF-Validator passes
# it. Without Blender, node packages or Chromium the tests are skipped, saying so.
set(ISOKIT_HEAD_SCAN_DIR ${CMAKE_CURRENT_BINARY_DIR}/head-scan)
add_test(NAME "head scan: extract" COMMAND sh -c
  "mkdir -p \"$1\" && \"$0\" extract \"$2\" --iso 1300 --largest --quiet -o \"$1/head.glb\" && echo '[{\"file\": \"head.glb\", \"compression\": \"none\"}]' > \"$1/manifest.json\""
  $<TARGET_FILE:isokit> ${ISOKIT_HEAD_SCAN_DIR} ${PROJECT_SOURCE_DIR}/samples/data/MRbrain_lps.nhdr)
set_tests_properties("head scan: extract" PROPERTIES FIXTURES_SETUP isokit_head_scan TIMEOUT 300)
isokit_blender_test("head scan: upright in blender" ${CMAKE_CURRENT_SOURCE_DIR}/blender/head_scan.py
  ${ISOKIT_HEAD_SCAN_DIR}/head.glb)
set_tests_properties("head scan: upright in blender" PROPERTIES FIXTURES_REQUIRED isokit_head_scan)
if(ISOKIT_NODE)
  add_test(NAME "head scan: three.js bounds" COMMAND ${ISOKIT_NODE} ${ISOKIT_JS_DIR}/three_bounds.mjs
    ${ISOKIT_HEAD_SCAN_DIR}/head.glb)
  add_test(NAME "head scan: glTF-Validator" COMMAND ${ISOKIT_NODE} ${ISOKIT_JS_DIR}/validate.mjs ${ISOKIT_HEAD_SCAN_DIR})
  set_tests_properties("head scan: three.js bounds" "head scan: glTF-Validator" PROPERTIES
    FIXTURES_REQUIRED isokit_head_scan SKIP_RETURN_CODE 77 TIMEOUT 300)
  set_tests_properties("head scan: three.js bounds" PROPERTIES LABELS browser)
  set_tests_properties("head scan: glTF-Validator" PROPERTIES LABELS validator)
endif()
# --- end head scan ---

# --- stream: out-of-core and blocked extraction give the in-core bytes ---
# stream_fixtures writes three odd-sized volumes into the build tree (blobs 301x257x263 u16 NRRD,
# waves 64x64x1000 f32 raw, grains 97x83x71 u8 gzip NRRD); stream_identity.sh compares the sha256
# of in-core, streamed (two --max-memory values, 1 and 2 threads) and merged (1, 2, 5, 17 blocks)
# PLY and GLB files for a 3-tap and a 65-tap filter; stream_faults.sh checks merge's refusals, a
# full disk and the memory floor. Needs python3 (JSON, the boundary-edge count).
add_executable(stream_fixtures ${CMAKE_CURRENT_SOURCE_DIR}/stream/stream_fixtures.cpp)
target_link_libraries(stream_fixtures PRIVATE isokit::io)
set(ISOKIT_STREAM_DIR ${CMAKE_CURRENT_BINARY_DIR}/stream-work)
add_test(NAME "stream: write volumes" COMMAND stream_fixtures ${ISOKIT_STREAM_DIR}/volumes)
set_tests_properties("stream: write volumes" PROPERTIES FIXTURES_SETUP isokit_stream_volumes TIMEOUT 300)
foreach(_case IN ITEMS blobs waves grains)
  foreach(_filter IN ITEMS central goss:4:65)
    add_test(NAME "stream: ${_case} ${_filter}" COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/stream/stream_identity.sh
      $<TARGET_FILE:isokit> ${ISOKIT_STREAM_DIR} ${_case} ${_filter})
    set_tests_properties("stream: ${_case} ${_filter}" PROPERTIES FIXTURES_REQUIRED isokit_stream_volumes
      LABELS stream TIMEOUT 1200)
  endforeach()
endforeach()
add_test(NAME "stream: faults" COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/stream/stream_faults.sh
  $<TARGET_FILE:isokit> ${ISOKIT_STREAM_DIR})
set_tests_properties("stream: faults" PROPERTIES FIXTURES_REQUIRED isokit_stream_volumes LABELS stream TIMEOUT 600)
# --- end stream ---

# --- mpi: extract --mpi under mpirun gives the in-core bytes (ISOKIT_MPI builds) ---
# mpi_identity.sh runs `mpirun --oversubscribe -np 1..4` on the stream fixtures' odd-sized volumes
# (blobs 301x257x263 u16, waves 64x64x1000 f32) with a 3-tap and a 65-tap filter and compares the
# sha256 with the in-core PLY; mpi_faults.sh kills a rank half way, fills the disk (ulimit -f) and
# checks the usage refusals; a build without ISOKIT_MPI checks that --mpi is refused. Needs
# python3 (JSON).
if(ISOKIT_MPI)
  # mpirun as root, up to 4 ranks on 2 cores, on a fresh machine with no MPI tuning:
  set(ISOKIT_MPI_ENV
    OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
    # one node: ranks start as mpirun's children, no ssh/rsh launcher (a minimal root has none)
    OMPI_MCA_plm=isolated
    # shared memory between the ranks, no probing of InfiniBand, OFI or TCP devices
    OMPI_MCA_btl=self,vader
    # the single-copy path (CMA) needs ptrace rights that containers and chroots may not grant
    OMPI_MCA_btl_vader_single_copy_mechanism=none
    # a chroot may have no /dev/shm; the segments go into the test folder instead
    OMPI_MCA_btl_vader_backing_directory=${ISOKIT_STREAM_DIR}
    # more ranks than cores: no binding to cores
    OMPI_MCA_hwloc_base_binding_policy=none OMPI_MCA_rmaps_base_oversubscribe=1)
  foreach(_case IN ITEMS blobs waves)
    foreach(_filter IN ITEMS central goss:4:65)
      add_test(NAME "mpi: ${_case} ${_filter}" COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_identity.sh
        $<TARGET_FILE:isokit> ${MPIEXEC_EXECUTABLE} ${ISOKIT_STREAM_DIR} ${_case} ${_filter})
      set_tests_properties("mpi: ${_case} ${_filter}" PROPERTIES FIXTURES_REQUIRED isokit_stream_volumes
        LABELS mpi ENVIRONMENT "${ISOKIT_MPI_ENV}" TIMEOUT 1200)
    endforeach()
  endforeach()
  add_test(NAME "mpi: faults" COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_faults.sh
    $<TARGET_FILE:isokit> ${MPIEXEC_EXECUTABLE} ${ISOKIT_STREAM_DIR})
  set_tests_properties("mpi: faults" PROPERTIES FIXTURES_REQUIRED isokit_stream_volumes
    LABELS mpi ENVIRONMENT "${ISOKIT_MPI_ENV}" TIMEOUT 600)
else()
  add_test(NAME "mpi: refused without ISOKIT_MPI" COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_refused.sh
    $<TARGET_FILE:isokit> ${ISOKIT_STREAM_DIR})
  set_tests_properties("mpi: refused without ISOKIT_MPI" PROPERTIES FIXTURES_REQUIRED isokit_stream_volumes
    LABELS mpi TIMEOUT 60)
endif()
# --- end mpi ---

# --- points: dividing cubes streamed, in blocks and under mpirun give the in-core bytes ---
# points_identity.sh on the stream fixtures: a denser set (--spacing) with central differences,
# Newton-projected points with a 65-tap filter on the f32 raw volume, and the gzip u8 volume's
# many crossed cells with --image-size; the first two also under mpirun -np 1..4 (ISOKIT_MPI).
set(_points_mpi "")
if(ISOKIT_MPI)
  set(_points_mpi ${MPIEXEC_EXECUTABLE})
endif()
add_test(NAME "points: blobs central --spacing 0.6" COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/stream/points_identity.sh
  $<TARGET_FILE:isokit> ${ISOKIT_STREAM_DIR} blobs central 60M 400M ${_points_mpi} -- --spacing 0.6)
add_test(NAME "points: waves goss:4:65 --project" COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/stream/points_identity.sh
  $<TARGET_FILE:isokit> ${ISOKIT_STREAM_DIR} waves goss:4:65 40M 400M ${_points_mpi} -- --project)
add_test(NAME "points: grains goss:4:65 --image-size 120" COMMAND sh
  ${CMAKE_CURRENT_SOURCE_DIR}/stream/points_identity.sh
  $<TARGET_FILE:isokit> ${ISOKIT_STREAM_DIR} grains goss:4:65 48M 400M -- --image-size 120)
set_tests_properties("points: blobs central --spacing 0.6" "points: waves goss:4:65 --project"
  "points: grains goss:4:65 --image-size 120" PROPERTIES FIXTURES_REQUIRED isokit_stream_volumes
  LABELS stream TIMEOUT 1200)
# Under the sanitizers the process's peak memory holds their shadow memory: the script then
# checks the formula against the budget but not VmHWM.
set(_points_env "")
if(ISOKIT_MPI)
  list(APPEND _points_env ${ISOKIT_MPI_ENV})
endif()
if(ISOKIT_SANITIZE)
  list(APPEND _points_env ISOKIT_SANITIZED=1)
endif()
if(_points_env)
  set_tests_properties("points: blobs central --spacing 0.6" "points: waves goss:4:65 --project"
    "points: grains goss:4:65 --image-size 120" PROPERTIES ENVIRONMENT "${_points_env}")
endif()
# --- end points ---
