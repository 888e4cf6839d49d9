find_package(Catch2 2 REQUIRED)
include(Catch)
add_executable(flotsam_tests main.cpp test_operators.cpp test_neighbours.cpp test_pressure_solvers.cpp
  test_scene_errors.cpp test_scene_keys.cpp test_hydrostatic.cpp test_projection_gain.cpp test_dam_break.cpp test_output.cpp test_wcsph.cpp test_buchner.cpp test_bodies.cpp
  test_meshes.cpp test_damping.cpp test_eddy_viscosity.cpp test_passive_solid.cpp test_projected_coupling.cpp test_tank_motion.cpp test_joints.cpp
  test_absorber.cpp test_obstacles.cpp test_symmetric_product.cpp test_quasi_newton.cpp
  test_coarse_cholesky.cpp test_validation.cpp test_study.cpp test_health.cpp test_checkpoint.cpp test_run_size.cpp test_geometry_checks.cpp)
target_compile_definitions(flotsam_tests PRIVATE FLOTSAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FLOTSAM_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}"
  FLOTSAM_PROGRAM="$<TARGET_FILE:flotsam>")
add_dependencies(flotsam_tests flotsam)  # the study tests run the program itself
target_link_libraries(flotsam_tests PRIVATE flotsam_app bullet_dep Catch2::Catch2 flotsam_warnings)
catch_discover_tests(flotsam_tests PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=passive")

# The program itself: every shipped scene passes `flotsam check`; a broken one is refused with
# file:line:column and a non-zero exit status.
file(GLOB scene_files ${PROJECT_SOURCE_DIR}/scenes/*.yaml)
foreach(scene ${scene_files})
  get_filename_component(scene_name ${scene} NAME_WE)
  add_test(NAME check_scene_${scene_name} COMMAND flotsam check ${scene})
endforeach()
# Every shipped study and every combination of its grid passes `flotsam study --check`.
file(GLOB study_files ${PROJECT_SOURCE_DIR}/scenes/studies/*.yaml)
foreach(study ${study_files})
  get_filename_component(study_name ${study} NAME_WE)
  add_test(NAME check_study_${study_name} COMMAND flotsam study --check ${study})
endforeach()
# A finished run whose validation entry is above its tolerance says so and exits with status 4.
set(failing_release run ${PROJECT_SOURCE_DIR}/scenes/release_2d.yaml --threads 1 --set validation.0.tolerance=0.001)
add_test(NAME run_reports_a_failed_validation COMMAND flotsam ${failing_release} -o ${CMAKE_CURRENT_BINARY_DIR}/release_failed_1.h5 --overwrite)
set_tests_properties(run_reports_a_failed_validation PROPERTIES PASS_REGULAR_EXPRESSION "velocity .* above 0.1 %: FAILED")
string(REPLACE ";" " " failing_release_args "${failing_release}")
add_test(NAME run_exits_4_on_a_failed_validation COMMAND sh -c "\"$<TARGET_FILE:flotsam>\" ${failing_release_args} -o ${CMAKE_CURRENT_BINARY_DIR}/release_failed_2.h5 --overwrite > /dev/null; test $? -eq 4")
# The release of a circle solved in the projection is within 1 % of the ideal fluid in its tank at R/10,
# heavy (s = 1.5, measured 0.35 %) and light (s = 0.5, 0.73 %; docs/accuracy.md).
add_test(NAME release_within_one_percent_at_r10 COMMAND flotsam run ${PROJECT_SOURCE_DIR}/scenes/release_2d.yaml --threads 1
  --set fluid.spacing=0.005 -o ${CMAKE_CURRENT_BINARY_DIR}/release_r10.h5 --overwrite)
set_tests_properties(release_within_one_percent_at_r10 PROPERTIES PASS_REGULAR_EXPRESSION "rms error within 1 %: passed")
add_test(NAME light_release_within_one_percent_at_r10 COMMAND flotsam run ${PROJECT_SOURCE_DIR}/scenes/release_2d.yaml --threads 1
  --set fluid.spacing=0.005 --set bodies.0.density=500 --set "validation.0.reference.formula=-g * (0.5 - 1) / (0.5 + 1.044) * t"
  -o ${CMAKE_CURRENT_BINARY_DIR}/light_release_r10.h5 --overwrite)
set_tests_properties(light_release_within_one_percent_at_r10 PROPERTIES PASS_REGULAR_EXPRESSION "rms error within 1 %: passed")
add_test(NAME check_rejects_bad_scene COMMAND flotsam check ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_scene.yaml)
set_tests_properties(check_rejects_bad_scene PROPERTIES WILL_FAIL TRUE)
add_test(NAME check_names_line_of_bad_key COMMAND flotsam check ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_scene.yaml)
set_tests_properties(check_names_line_of_bad_key PROPERTIES
  PASS_REGULAR_EXPRESSION "bad_scene.yaml:5:3: fluid.spacng: unknown key. did you mean 'spacing'")

# ParaView reads the XDMF sidecar (only where ParaView's pvbatch is installed).
find_program(PVBATCH pvbatch)
if(PVBATCH)
  add_test(NAME paraview_run COMMAND flotsam run ${PROJECT_SOURCE_DIR}/scenes/water_entry_2d.yaml
    -o ${CMAKE_CURRENT_BINARY_DIR}/paraview_check.h5 --overwrite --set time.end=0.02 --set output.every=0.01)
  set_tests_properties(paraview_run PROPERTIES FIXTURES_SETUP paraview_file)
  add_test(NAME paraview_reads_xdmf COMMAND ${PVBATCH} ${PROJECT_SOURCE_DIR}/tools/check_xdmf_paraview.py
    ${CMAKE_CURRENT_BINARY_DIR}/paraview_check.xdmf)
  set_tests_properties(paraview_reads_xdmf PROPERTIES FIXTURES_REQUIRED paraview_file)
endif()

# A scene whose bodies are all koshizuka-oka builds no Bullet world, and `flotsam check` says so.
add_test(NAME check_passive_solids_need_no_bullet COMMAND flotsam check ${PROJECT_SOURCE_DIR}/scenes/water_entry_2d.yaml
  --set coupling=koshizuka-oka)
set_tests_properties(check_passive_solids_need_no_bullet PROPERTIES
  PASS_REGULAR_EXPRESSION "Bullet world: none \\(every body is koshizuka-oka\\)")

# tools/compare_coupling.py runs a scene under the three couplings and tabulates the trajectories.
find_program(DEBIAN_PYTHON /usr/bin/python3)
if(DEBIAN_PYTHON)
  add_test(NAME compare_coupling_tool COMMAND ${DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/tools/compare_coupling.py
    ${PROJECT_SOURCE_DIR}/scenes/water_entry_2d.yaml --flotsam $<TARGET_FILE:flotsam>
    --out ${CMAKE_CURRENT_BINARY_DIR}/compare_coupling --set time.end=0.02 --set output.every=0.01)
  set_tests_properties(compare_coupling_tool PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1"
    PASS_REGULAR_EXPRESSION "\\| heavy \\| koshizuka-oka \\| \\[0\\.9[0-9]+, 0\\.5[0-9]+\\]")
endif()

# tools/added_mass_2d.py (the release's ideal-fluid reference in its tank): the unbounded limit and convergence.
if(DEBIAN_PYTHON)
  add_test(NAME added_mass_tool_self_test COMMAND ${DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/tools/added_mass_2d.py --self-test)
endif()
# The rule that a function reads at once: none in src/, fluid/, bodies/ over 120 lines (tools/function_lengths.py).
if(DEBIAN_PYTHON)
  add_test(NAME no_function_over_120_lines COMMAND ${DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/tools/function_lengths.py
           --root ${PROJECT_SOURCE_DIR})
endif()
# tools/angle_decay.py (peaks, damping ratio per cycle, settling time) on a damped oscillator it knows.
if(DEBIAN_PYTHON)
  add_test(NAME angle_decay_tool_self_test COMMAND ${DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/tools/angle_decay.py --self-test)
endif()

# The coupling tool's table of the obstacles' forces, on the flood (a short run).
if(DEBIAN_PYTHON)
  add_test(NAME compare_coupling_tool_forces COMMAND ${DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/tools/compare_coupling.py
    ${PROJECT_SOURCE_DIR}/scenes/flood_2d.yaml --flotsam $<TARGET_FILE:flotsam>
    --out ${CMAKE_CURRENT_BINARY_DIR}/compare_coupling_flood --set time.end=0.01 --set output.every=0.005)
  set_tests_properties(compare_coupling_tool_forces PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1"
    PASS_REGULAR_EXPRESSION "\\| wall_force \\| koshizuka-oka \\| [0-9.e+-]+ \\|")
endif()

# tools/render_sequence.py: a PNG per frame of a 2D run and of a 3D one (matplotlib's view where
# ParaView is not installed).
if(DEBIAN_PYTHON)
  add_test(NAME render_runs COMMAND ${CMAKE_COMMAND} -E env OMP_NUM_THREADS=1 sh -c
    "$<TARGET_FILE:flotsam> run ${PROJECT_SOURCE_DIR}/scenes/flood_2d.yaml -o ${CMAKE_CURRENT_BINARY_DIR}/render_2d.h5 --overwrite --set time.end=0.004 --set output.every=0.002 && $<TARGET_FILE:flotsam> run ${PROJECT_SOURCE_DIR}/scenes/flood_3d.yaml -o ${CMAKE_CURRENT_BINARY_DIR}/render_3d.h5 --overwrite --set fluid.spacing=0.03 --set time.end=0.004 --set output.every=0.002")
  set_tests_properties(render_runs PROPERTIES FIXTURES_SETUP render_files)
  add_test(NAME render_sequence_2d COMMAND ${DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/tools/render_sequence.py
    ${CMAKE_CURRENT_BINARY_DIR}/render_2d.h5 -o ${CMAKE_CURRENT_BINARY_DIR}/render_2d)
  add_test(NAME render_sequence_3d COMMAND ${DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/tools/render_sequence.py
    ${CMAKE_CURRENT_BINARY_DIR}/render_3d.h5 -o ${CMAKE_CURRENT_BINARY_DIR}/render_3d --renderer matplotlib)
  set_tests_properties(render_sequence_2d render_sequence_3d PROPERTIES FIXTURES_REQUIRED render_files
    PASS_REGULAR_EXPRESSION "3 frames -> ")
endif()

# Runs killed with SIGKILL at random moments, a frame written every step: each file must open with all
# the frames it lists whole, and open for any reader after `flotsam unlock` (tools/kill_test.py,
# docs/reliability.md). A dam break and a scene with a body and probes, 12 kills each.
if(DEBIAN_PYTHON)
  add_test(NAME killed_runs_leave_readable_files COMMAND ${DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/tools/kill_test.py
    --program $<TARGET_FILE:flotsam> --runs 12 --seed 3)
  add_test(NAME killed_runs_with_bodies_leave_readable_files COMMAND ${DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/tools/kill_test.py
    --program $<TARGET_FILE:flotsam> --runs 12 --seed 4 --end 0.5 --scene ${PROJECT_SOURCE_DIR}/scenes/floating_box_2d.yaml)
  # SIGTERM and SIGINT: the step finishes, a last frame, the file closed, exit status 143 and 130.
  add_test(NAME terminated_runs_close_their_files COMMAND ${DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/tools/kill_test.py
    --program $<TARGET_FILE:flotsam> --runs 3 --seed 5 --signal term --every 0.01 --end 0.5 --scene ${PROJECT_SOURCE_DIR}/scenes/floating_box_2d.yaml)
  add_test(NAME interrupted_runs_close_their_files COMMAND ${DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/tools/kill_test.py
    --program $<TARGET_FILE:flotsam> --runs 3 --seed 6 --signal int)

  # Checkpoints and resume (tools/resume_test.py): runs with bodies, contacts and a hinge stopped at random
  # moments and resumed from their last checkpoint reproduce the uninterrupted run, every dataset equal
  # bit for bit on one thread and on two. SIGKILL (the checkpoint every 0.03 s, or every step, so that
  # kills land in its writes), and SIGTERM, whose message must say how to resume.
  set(resume_scene ${PROJECT_SOURCE_DIR}/tests/data/resume_2d.yaml)
  add_test(NAME killed_runs_resume_to_the_uninterrupted_run COMMAND ${DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/tools/resume_test.py
    --program $<TARGET_FILE:flotsam> --scene ${resume_scene} --runs 5 --seed 7)
  add_test(NAME runs_killed_in_checkpoint_writes_resume COMMAND ${DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/tools/resume_test.py
    --program $<TARGET_FILE:flotsam> --scene ${resume_scene} --runs 4 --seed 8 --set output.checkpoint_every=1e-6)
  add_test(NAME terminated_runs_resume_to_the_uninterrupted_run COMMAND ${DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/tools/resume_test.py
    --program $<TARGET_FILE:flotsam> --scene ${resume_scene} --runs 3 --seed 9 --signal term)
  # 3D: a box turning about a tilted axis (Bullet's world-frame inertia follows its pose) and a hinge about x
  add_test(NAME killed_3d_runs_resume_to_the_uninterrupted_run COMMAND ${DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/tools/resume_test.py
    --program $<TARGET_FILE:flotsam> --scene ${PROJECT_SOURCE_DIR}/tests/data/resume_3d.yaml --runs 3 --seed 11)
  add_test(NAME killed_runs_on_two_threads_resume COMMAND ${DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/tools/resume_test.py
    --program $<TARGET_FILE:flotsam> --scene ${resume_scene} --runs 3 --seed 10 --threads 2)
endif()

# A resume refused: the scene changed in keys that change the run, each named with both values; a run
# resumed with a later time.end goes on (its end is one of the keys that may change).
add_test(NAME resume_fixture COMMAND flotsam run ${PROJECT_SOURCE_DIR}/tests/data/resume_2d.yaml --threads 1
  -o ${CMAKE_CURRENT_BINARY_DIR}/resume_fixture.h5 --overwrite --set time.end=0.1)
set_tests_properties(resume_fixture PROPERTIES FIXTURES_SETUP resume_files)
# The tests below open the fixture's output, which a resume locks while it writes: one at a time (ctest -j).
set_tests_properties(resume_fixture PROPERTIES RESOURCE_LOCK resume_fixture_output)
add_test(NAME resume_refuses_a_changed_scene COMMAND flotsam run ${PROJECT_SOURCE_DIR}/tests/data/resume_2d.yaml
  --resume ${CMAKE_CURRENT_BINARY_DIR}/resume_fixture.h5 --set time.end=0.1 --set fluid.viscosity=2e-6 --set time.max_dt=0.001)
set_tests_properties(resume_refuses_a_changed_scene PROPERTIES FIXTURES_REQUIRED resume_files RESOURCE_LOCK resume_fixture_output
  PASS_REGULAR_EXPRESSION "cannot resume .*resume_fixture.h5 from its checkpoint .*resume_fixture.checkpoint.h5.*\n  fluid.viscosity: 1e-06 in the checkpoint, 2e-06 now\n  time.max_dt: 0.002 in the checkpoint, 0.001 now")
add_test(NAME resume_refuses_a_run_without_checkpoint COMMAND flotsam run ${PROJECT_SOURCE_DIR}/tests/data/resume_2d.yaml
  --resume ${PROJECT_SOURCE_DIR}/tests/data/resume_2d.yaml)
set_tests_properties(resume_refuses_a_run_without_checkpoint PROPERTIES
  PASS_REGULAR_EXPRESSION "checkpoint .*resume_2d.checkpoint.h5: no such file")

# An output that cannot be written is refused before the run, saying why: a missing directory, a disk
# without room for what the run will write at the least (docs/reliability.md). A file that is not HDF5
# cannot be unlocked.
add_test(NAME run_refuses_a_missing_output_directory COMMAND flotsam run ${PROJECT_SOURCE_DIR}/scenes/hydrostatic_2d.yaml
  -o /nonexistent_flotsam_dir/run.h5)
set_tests_properties(run_refuses_a_missing_output_directory PROPERTIES
  PASS_REGULAR_EXPRESSION "output /nonexistent_flotsam_dir/run.h5: the directory /nonexistent_flotsam_dir does not exist")
add_test(NAME run_refuses_an_output_its_disk_cannot_hold COMMAND flotsam run ${PROJECT_SOURCE_DIR}/scenes/dam_break_3d.yaml
  --set time.end=100 --set output.every=1e-6 --set time.max_dt=1e-6 -o ${CMAKE_CURRENT_BINARY_DIR}/too_big.h5 --overwrite)
set_tests_properties(run_refuses_an_output_its_disk_cannot_hold PROPERTIES
  PASS_REGULAR_EXPRESSION "the run will write at least 357 TB [(]100000001 frames of 54848 particles, the statistics and two checkpoints[)] and its disk has .* free. write fewer frames")
add_test(NAME unlock_refuses_a_file_that_is_not_hdf5 COMMAND flotsam unlock ${PROJECT_SOURCE_DIR}/CMakeLists.txt)
set_tests_properties(unlock_refuses_a_file_that_is_not_hdf5 PROPERTIES PASS_REGULAR_EXPRESSION "cannot open it as an HDF5 file")

# A short run of the 2D flood: bodies resting on the floor (Bullet's contacts), an obstacle, probes, the
# strong coupling. Under the sanitize preset it is the scene with bodies that AddressSanitizer and
# UndefinedBehaviorSanitizer watch from end to end (docs/reliability.md).
add_test(NAME short_run_with_bodies_and_contacts COMMAND flotsam run ${PROJECT_SOURCE_DIR}/scenes/flood_2d.yaml
  --set time.end=0.03 --set output.every=0.01 -o ${CMAKE_CURRENT_BINARY_DIR}/short_flood.h5 --overwrite)
set_tests_properties(short_run_with_bodies_and_contacts PROPERTIES PASS_REGULAR_EXPRESSION "summary: [0-9]+ steps to t = 0.03 s")
add_test(NAME resume_goes_on_to_a_later_end COMMAND flotsam run ${PROJECT_SOURCE_DIR}/tests/data/resume_2d.yaml
  --threads 1 --resume ${CMAKE_CURRENT_BINARY_DIR}/resume_fixture.h5 --set time.end=0.15)
set_tests_properties(resume_goes_on_to_a_later_end PROPERTIES FIXTURES_REQUIRED resume_files RESOURCE_LOCK resume_fixture_output
  PASS_REGULAR_EXPRESSION "resumed from .*resume_fixture.checkpoint.h5 at step [0-9]+, t = 0.09[0-9]* s.*summary: [0-9]+ steps to t = 0.15 s")

# The guards against lost or silently wrong data (tests/cli_guards.py, docs/reliability.md): an output owned
# by one process (a second run, a resume or an unlock of a live run refused, naming its process), no file
# replaced that flotsam did not write and an earlier output only with --overwrite, a damaged checkpoint
# refused before the output is touched.
if(DEBIAN_PYTHON)
  foreach(guard OutputReplacement OutputOwnership DamagedCheckpoint SlowRun)
    add_test(NAME guards_${guard} COMMAND ${DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli_guards.py
      --program $<TARGET_FILE:flotsam> ${guard})
  endforeach()
endif()

# Sized before it starts (src/run_size.hpp): `check` prints the particle counts and the estimates before
# building; a scene whose estimate exceeds the machine's memory is refused by `run` with the figure, the
# key and a spacing that fits, and `check` says so without building it. --threads is checked.
add_test(NAME check_prints_the_size_first COMMAND flotsam check ${PROJECT_SOURCE_DIR}/scenes/dam_break_3d.yaml)
set_tests_properties(check_prints_the_size_first PROPERTIES PASS_REGULAR_EXPRESSION
  "size \\(estimated before building\\): about 8000 water, 46848 wall and 0 body particles; peak memory about [0-9.]+ MB; the output at least [0-9.]+ MB\nparticles: 8000 water, 46848 wall")
add_test(NAME run_refuses_a_scene_larger_than_memory COMMAND flotsam run ${PROJECT_SOURCE_DIR}/scenes/dam_break_3d.yaml
  --set fluid.spacing=1e-5 -o ${CMAKE_CURRENT_BINARY_DIR}/too_large.h5)
set_tests_properties(run_refuses_a_scene_larger_than_memory PROPERTIES PASS_REGULAR_EXPRESSION
  "--set fluid.spacing: fluid.spacing: at 1e-05 m the run needs about [0-9.e+]+ GB of memory \\([0-9.e+]+ million particles at about [0-9]+ bytes each\\) and this machine has [0-9.]+ GB available; a spacing of 0.00[0-9]+ m or more would fit")
add_test(NAME check_does_not_build_a_scene_larger_than_memory COMMAND flotsam check ${PROJECT_SOURCE_DIR}/scenes/dam_break_3d.yaml
  --set fluid.spacing=1e-5)
set_tests_properties(check_does_not_build_a_scene_larger_than_memory PROPERTIES TIMEOUT 10 PASS_REGULAR_EXPRESSION
  "warning: .*this machine has .* available.*\n  `flotsam run` refuses it on this machine; the scene is not built here")
add_test(NAME run_refuses_zero_threads COMMAND flotsam run ${PROJECT_SOURCE_DIR}/scenes/hydrostatic_2d.yaml --threads 0)
set_tests_properties(run_refuses_zero_threads PROPERTIES PASS_REGULAR_EXPRESSION "--threads: Value 0 not in range 1 to 4096")
add_test(NAME run_warns_of_more_threads_than_cores COMMAND flotsam run ${PROJECT_SOURCE_DIR}/scenes/hydrostatic_2d.yaml
  --threads 999 --set time.end=0.002 -o ${CMAKE_CURRENT_BINARY_DIR}/many_threads.h5 --overwrite)
set_tests_properties(run_warns_of_more_threads_than_cores PROPERTIES PASS_REGULAR_EXPRESSION
  "warning: --threads 999 is more than the [0-9]+ cores this process may use")

# A time step that collapses (walls shaken at 10^12 m/s) stops the run at once, saying why.
add_test(NAME run_stops_when_the_step_collapses COMMAND flotsam run ${PROJECT_SOURCE_DIR}/scenes/hydrostatic_2d.yaml
  --set tank.motion.kind=harmonic_translation --set "tank.motion.direction=[1, 0]" --set tank.motion.amplitude=1
  --set tank.motion.angular_frequency=1e12 -o ${CMAKE_CURRENT_BINARY_DIR}/collapsed_step.h5 --overwrite)
set_tests_properties(run_stops_when_the_step_collapses PROPERTIES PASS_REGULAR_EXPRESSION
  "run stopped: at t = 0 s .step 0. the stable time step fell to [0-9.e-]+ s, below 1e-9 of the run's length.*moves at 1e.12 m/s")
# One that gravity alone would collapse (1e30 m/s^2) is refused before the run, at the key.
add_test(NAME run_refuses_a_gravity_that_collapses_the_step COMMAND flotsam run ${PROJECT_SOURCE_DIR}/scenes/hydrostatic_2d.yaml
  --set "gravity=[0, -1e30]" -o ${CMAKE_CURRENT_BINARY_DIR}/collapsed_step_g.h5 --overwrite)
set_tests_properties(run_refuses_a_gravity_that_collapses_the_step PROPERTIES PASS_REGULAR_EXPRESSION
  "--set gravity: gravity: its step limit, [0-9.e-]+ s .0.25 sqrt.h / .g.*is below 1e-9 of time.end = 2 s")
