find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(granstudy_tests
  test_collision.cpp
  test_friction.cpp
  test_conservation.cpp
  test_neighbor.cpp
  test_fastpath_checkpoint.cpp
  test_simd_paths.cpp
  test_settle.cpp
  test_params_scene.cpp
  test_study.cpp
  test_db.cpp
  test_figures.cpp
  test_shard.cpp
  test_threads.cpp
  test_stall.cpp
  test_energy.cpp
  test_lammps_reference.cpp
  test_report.cpp
  test_sweep_board.cpp
  test_process.cpp
  test_sbatch_options.cpp
  heap_count.cpp)
target_link_libraries(granstudy_tests PRIVATE granstudy::cli_board granstudy::engine granstudy::db granstudy::study granstudy::runner granstudy::figures
  granstudy::report granstudy::warnings GTest::gtest_main)
target_compile_definitions(granstudy_tests PRIVATE GRANSTUDY_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(granstudy_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# CLI smoke tests: what a user types.
set(GS $<TARGET_FILE:granstudy>)
add_test(NAME cli.help COMMAND ${GS} --help)
add_test(NAME cli.simulate_help COMMAND ${GS} simulate --help)
add_test(NAME cli.params COMMAND ${GS} params)
add_test(NAME cli.bad_key COMMAND ${GS} simulate --set nonsense=1)
add_test(NAME cli.bad_value COMMAND ${GS} simulate --set kn=-5)
add_test(NAME cli.missing_start COMMAND ${GS} simulate --start /nonexistent/start.data)
set_tests_properties(cli.bad_key PROPERTIES PASS_REGULAR_EXPRESSION "parameter nonsense=1: unknown parameter")
set_tests_properties(cli.bad_value PROPERTIES PASS_REGULAR_EXPRESSION "parameter kn=-5: must be > 0")
set_tests_properties(cli.missing_start PROPERTIES PASS_REGULAR_EXPRESSION "start file does not exist")
# Exit status 2 for bad input, checked by a wrapper.
add_test(NAME cli.bad_input_exit_status
  COMMAND ${CMAKE_COMMAND} -DGS=${GS} -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit2.cmake)
add_test(NAME cli.tiny_simulation
  COMMAND ${GS} simulate --set N=60 --set Lx=4 --set Ly=4 --set phi_i=0.3 --set ke_stop=1e-6
          --set bulk_bottom=1 --set bulk_top=1 --quiet
          --dump ${CMAKE_CURRENT_BINARY_DIR}/tiny.dump --json ${CMAKE_CURRENT_BINARY_DIR}/tiny.json)
set_tests_properties(cli.tiny_simulation PROPERTIES PASS_REGULAR_EXPRESSION "status +converged")
add_test(NAME cli.start_file_roundtrip
  COMMAND ${CMAKE_COMMAND} -DGS=${GS} -DDIR=${CMAKE_CURRENT_BINARY_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/start_file.cmake)

# The sweep, end to end.
add_test(NAME run.resume_after_sigkill
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_resume.sh ${GS} ${CMAKE_CURRENT_BINARY_DIR}/run_resume)
add_test(NAME run.two_processes_one_database
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_concurrent.sh ${GS} ${CMAKE_CURRENT_BINARY_DIR}/run_concurrent)
add_test(NAME run.claims_jobs_that_joined_later
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_joined_later.sh ${GS} ${CMAKE_CURRENT_BINARY_DIR}/run_joined_later)
add_test(NAME run.stalled_job_ends
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_stalled.sh ${GS} ${CMAKE_CURRENT_BINARY_DIR}/run_stalled)
add_test(NAME run.not_a_packing_is_not_done
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_not_a_packing.sh ${GS} ${CMAKE_CURRENT_BINARY_DIR}/run_not_a_packing)
add_test(NAME db.readers_and_paths
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/readers_and_paths.sh ${GS} ${CMAKE_CURRENT_BINARY_DIR}/readers_and_paths)
add_test(NAME run.busy_database_is_busy
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_busy_database.sh ${GS} ${CMAKE_CURRENT_BINARY_DIR}/run_busy_database)
set_tests_properties(run.busy_database_is_busy PROPERTIES TIMEOUT 180)
add_test(NAME run.other_arithmetic_restarts
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_other_arithmetic.sh ${GS} ${CMAKE_CURRENT_BINARY_DIR}/run_other_arithmetic)
add_test(NAME run.bad_input
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_bad_input.sh ${GS} ${CMAKE_CURRENT_BINARY_DIR}/run_bad_input)
set_tests_properties(run.resume_after_sigkill run.two_processes_one_database PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
add_test(NAME cli.run_help COMMAND ${GS} run --help)

# granstudy figure on the quick study writes non-empty CSVs and PNGs.
add_test(NAME figure.on_the_quick_study
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/figure_smoke.sh ${GS} ${CMAKE_CURRENT_BINARY_DIR}/figure_smoke
          ${PROJECT_SOURCE_DIR})
set_tests_properties(figure.on_the_quick_study PROPERTIES TIMEOUT 900 FIXTURES_SETUP quick_db)
# The committed figures are what the committed results (studies/results/) give.
add_test(NAME figure.committed_results
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/committed_results.sh ${GS} ${CMAKE_CURRENT_BINARY_DIR}/committed_results
          ${PROJECT_SOURCE_DIR})

# granstudy report: the committed page regenerates byte for byte, its HTML is
# self-contained, and a doctored database turns claims "not reproduced".
add_test(NAME report.regenerates_committed
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report_committed.sh ${GS} ${CMAKE_CURRENT_BINARY_DIR}/report_committed
          ${PROJECT_SOURCE_DIR})
add_test(NAME report.doctored_database
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report_doctored.sh ${GS} ${CMAKE_CURRENT_BINARY_DIR}/report_doctored
          ${PROJECT_SOURCE_DIR})
add_test(NAME report.help COMMAND ${GS} report --help)
# The committed report.html in headless Chromium (scripts/setup.sh installs
# chromium-headless-shell): every figure laid out, nothing external, a
# screenshot that is not blank (issue 54, item 9).
add_test(NAME report.in_a_browser
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report_browser.sh ${PROJECT_SOURCE_DIR}/studies/report
          ${CMAKE_CURRENT_BINARY_DIR}/report_browser)
set_tests_properties(report.in_a_browser PROPERTIES TIMEOUT 300)
# Values read from a database are input: no crash, no verdict or point from an
# unreadable result, disagreeing files refused (issue 53, items 3 and 4).
add_test(NAME report.hostile_values
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hostile_values.sh ${GS} ${CMAKE_CURRENT_BINARY_DIR}/hostile_values ${PROJECT_SOURCE_DIR})
set_tests_properties(report.hostile_values PROPERTIES TIMEOUT 300)
# Messages that said the wrong thing, each as a user meets it (issue 53, item 10).
add_test(NAME cli.messages_say_what_is
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/messages.sh ${GS} ${CMAKE_CURRENT_BINARY_DIR}/messages ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.messages_say_what_is PROPERTIES TIMEOUT 300)
# No shell runs on a path, a job id or a study name (issue 53, item 1).
add_test(NAME cli.hostile_names_run_no_shell
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hostile_names.sh ${GS} ${CMAKE_CURRENT_BINARY_DIR}/hostile_names ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.hostile_names_run_no_shell PROPERTIES TIMEOUT 300)

# Every SIMD path this CPU has gives the scalar engine's bits (golden MD5s).
add_test(NAME engine.simd_paths_same_bits
  COMMAND ${CMAKE_COMMAND} -DGS=${GS} -DDIR=${CMAKE_CURRENT_BINARY_DIR}/simd_paths -P ${CMAKE_CURRENT_SOURCE_DIR}/simd_paths_same_bits.cmake)

# A corrupted checkpoint restarts its job from step 0 (not a failure).
add_test(NAME run.bad_checkpoint_restarts
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_bad_checkpoint.sh ${GS} ${CMAKE_CURRENT_BINARY_DIR}/run_bad_checkpoint)
set_tests_properties(run.bad_checkpoint_restarts PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)

# Shards and merge on one machine; then a real single-node Slurm started by the
# test itself (Debian's slurm-wlm, installed by scripts/setup.sh): a job array,
# one task requeued at USR1, merged, equal to a one-process run.
add_test(NAME run.shards_merge
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_shards_merge.sh ${GS} ${CMAKE_CURRENT_BINARY_DIR}/run_shards_merge
          ${PROJECT_SOURCE_DIR})
add_test(NAME slurm.array_requeue_merge
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_array.sh ${GS} ${CMAKE_CURRENT_BINARY_DIR}/slurm_array
          ${PROJECT_SOURCE_DIR})
set_tests_properties(run.shards_merge PROPERTIES TIMEOUT 300)
set_tests_properties(slurm.array_requeue_merge PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
add_test(NAME cli.slurm_help COMMAND ${GS} slurm --help)
# A submit missing both of its required options names both, in one line.
add_test(NAME cli.slurm_submit_names_every_missing_option
  COMMAND ${GS} slurm submit ${PROJECT_SOURCE_DIR}/studies/fig7_full.json --dry-run)
set_tests_properties(cli.slurm_submit_names_every_missing_option PROPERTIES
  PASS_REGULAR_EXPRESSION "slurm submit needs --dir D \\(a directory on the cluster's shared filesystem\\) and --shards N")
add_test(NAME cli.merge_help COMMAND ${GS} merge --help)

# A database that cannot grow (ulimit -f: writes fail as on a full disk):
# exit 1 with one line, nothing marked failed, integrity ok, resumes to the same tables.
add_test(NAME run.disk_full_loses_nothing
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_disk_full.sh ${GS} ${CMAKE_CURRENT_BINARY_DIR}/run_disk_full
          ${PROJECT_SOURCE_DIR})
add_test(NAME run.read_only_database_loses_nothing
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_read_only.sh ${GS} ${CMAKE_CURRENT_BINARY_DIR}/run_read_only
          ${PROJECT_SOURCE_DIR})
set_tests_properties(run.read_only_database_loses_nothing PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
set_tests_properties(run.disk_full_loses_nothing PROPERTIES TIMEOUT 300)
add_subdirectory(fuzz)

# granstudy measure on dumps and data files: the study's own numbers, bad files refused.
add_test(NAME cli.measure_dump_and_data
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/measure_files.sh ${GS} ${CMAKE_CURRENT_BINARY_DIR}/measure_files)
add_test(NAME cli.measure_help COMMAND ${GS} measure --help)

# The layer rule (cmake/layers.cmake): a stand-in graph passes as built and
# fails, naming the path, when db links the runner.
add_test(NAME build.layers_as_built
  COMMAND ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/layers -B ${CMAKE_CURRENT_BINARY_DIR}/layers_ok)
add_test(NAME build.layers_wrong_link_fails
  COMMAND ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/layers -B ${CMAKE_CURRENT_BINARY_DIR}/layers_wrong -DWRONG=runner_in_db)
set_tests_properties(build.layers_wrong_link_fails PROPERTIES
  PASS_REGULAR_EXPRESSION "granstudy_figures must not link granstudy_runner: granstudy_figures -> granstudy_db -> granstudy_runner")

# The README's command table is the registry's; every command's help answers both ways.
add_test(NAME cli.readme_command_table
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/readme_commands.sh ${GS} ${PROJECT_SOURCE_DIR}/README.md)
add_test(NAME cli.help_command COMMAND ${GS} help run)
set_tests_properties(cli.help_command PROPERTIES PASS_REGULAR_EXPRESSION "usage: granstudy run STUDY.json")
if(TARGET granstudy-bench)
  # The benchmark parses as the CLI does (cli/args.hpp); it runs here only once, tiny (below).
  add_test(NAME bench.help COMMAND $<TARGET_FILE:granstudy-bench> --help)
  add_test(NAME bench.bad_option COMMAND $<TARGET_FILE:granstudy-bench> --no-lamps)
  set_tests_properties(bench.bad_option PROPERTIES
    PASS_REGULAR_EXPRESSION "unknown option --no-lamps \\(did you mean --no-lammps\\?\\)")
  add_test(NAME bench.dense_out_needs_a_directory
    COMMAND $<TARGET_FILE:granstudy-bench> --no-lammps --dense-out ${CMAKE_CURRENT_BINARY_DIR}/no_such_dir/pile.data)
  set_tests_properties(bench.dense_out_needs_a_directory PROPERTIES
    PASS_REGULAR_EXPRESSION "--dense-out .*: no directory .*no_such_dir")
  # (The one run of the benchmark here, 200 grains for 20 steps: the pile it
  # writes is a data file that a dense phase starts from again.)
  add_test(NAME bench.dense_out_round_trip
    COMMAND bash -c "set -e; d='${CMAKE_CURRENT_BINARY_DIR}/dense_out'; rm -rf \"$d\"; mkdir -p \"$d\"; \
      '${GS}' scene --set N=200 --set Lx=5 --set Ly=5 --out \"$d/start.data\" > /dev/null; \
      b='$<TARGET_FILE:granstudy-bench>'; \
      \"$b\" --no-lammps --dense-from \"$d/start.data\" --dense-steps 20 --dense-repeat 1 --dense-out \"$d/out.data\" --workdir \"$d/w\" | grep 'written to'; \
      test ! -e \"$d/out.data.part\"; \
      \"$b\" --no-lammps --dense-from \"$d/out.data\" --dense-steps 20 --dense-repeat 1 --workdir \"$d/w\" | grep -E 'N=200 +steps=20 '")
  set_tests_properties(bench.dense_out_round_trip PROPERTIES PASS_REGULAR_EXPRESSION "N=200 +steps=20 ")
  # --dense-warmup carries granstudy's state to the timed runs whole, the
  # contacts' tangential history with it: W + 1 + S steps from a pile (200
  # grains let fall 200,000 steps, ≈ 2.4 touching pairs a grain) write the
  # same file, byte for byte, as W + 1 + S plain steps (a pile written and read
  # again between them, its history lost, does not), and the timed steps
  # allocate nothing. Refused where there is no dense phase of both codes.
  add_test(NAME bench.dense_warmup_keeps_the_history
    COMMAND bash -c "set -e; d='${CMAKE_CURRENT_BINARY_DIR}/dense_warmup'; rm -rf \"$d\"; mkdir -p \"$d\"; \
      '${GS}' scene --set N=200 --set Lx=5 --set Ly=5 --out \"$d/start.data\" > /dev/null; \
      b='$<TARGET_FILE:granstudy-bench>'; \
      \"$b\" --no-lammps --dense-from \"$d/start.data\" --dense-steps 200000 --dense-repeat 1 --dense-out \"$d/pile.data\" --workdir \"$d/w\" > /dev/null; \
      \"$b\" --no-lammps --dense-from \"$d/pile.data\" --dense-steps 31 --dense-repeat 1 --dense-out \"$d/plain.data\" --workdir \"$d/w\" > /dev/null; \
      \"$b\" --no-lammps --dense-from \"$d/pile.data\" --dense-warmup 10 --dense-steps 20 --dense-repeat 2 --dense-out \"$d/warm.data\" --workdir \"$d/w\" > \"$d/warm.out\"; \
      grep -q 'heap allocations in 40 timed steps: 0,' \"$d/warm.out\"; \
      cmp \"$d/plain.data\" \"$d/warm.data\"; \
      ! \"$b\" --no-lammps --pour-steps 10 --dense-warmup 5 2> \"$d/refused.err\"; \
      grep -q 'not with --pour-steps' \"$d/refused.err\"; \
      grep -E 'steps after 10 [+] 1 untimed' \"$d/warm.out\"")
  set_tests_properties(bench.dense_warmup_keeps_the_history PROPERTIES PASS_REGULAR_EXPRESSION "20 steps after 10 [+] 1 untimed")
  # --progress-ab runs a whole job through the runner with and without progress
  # rows (one pair of a 150-grain pile, ~1 s): both end in the same packing
  # (else it exits 2), and it prints the pair and the medians.
  add_test(NAME bench.progress_ab_runs
    COMMAND $<TARGET_FILE:granstudy-bench> --set N=150 --set Lx=4 --set Ly=4 --progress-ab 1
            --workdir ${CMAKE_CURRENT_BINARY_DIR}/progress_ab)
  set_tests_properties(bench.progress_ab_runs PROPERTIES
    PASS_REGULAR_EXPRESSION "pair 1 \\(AB\\): A [0-9.]+ s  B [0-9.]+ s .*z [0-9.]+ both\\).*median wall: A")
endif()
# The cost-against-N table from the committed run behind docs/performance.md's
# (its poured 500,000 cells as the doc gives them), and a --summary without
# a log refused.
add_test(NAME bench.cost_table_summary
  COMMAND bash ${PROJECT_SOURCE_DIR}/bench/cost_against_n.sh --summary
          ${PROJECT_SOURCE_DIR}/bench/cost_against_n.2026-12-24c.log)
set_tests_properties(bench.cost_table_summary PROPERTIES PASS_REGULAR_EXPRESSION
  "\\| poured500000 \\| 2\\.18e\\+07 \\(-39\\.1 %\\) \\| 5\\.46e\\+06 \\(-52\\.6 %\\) \\| 4\\.00x \\| flat \\| 629 \\(558\\) \\| 4\\.89e\\+07 \\(-7\\.9 %\\) \\| 4\\.83e\\+06 \\(-52\\.6 %\\) \\| 10\\.12x \\| flat \\| 423 \\(415\\) \\|")
# The static table's (--warmup, both laws: the table of docs/performance.md;
# its tiled 512,000 row, the one under 2.8x, as the doc gives it).
add_test(NAME bench.cost_table_summary_static
  COMMAND bash ${PROJECT_SOURCE_DIR}/bench/cost_against_n.sh --summary
          ${PROJECT_SOURCE_DIR}/bench/cost_against_n.2026-12-24f.log)
set_tests_properties(bench.cost_table_summary_static PROPERTIES PASS_REGULAR_EXPRESSION
  "\\| tiled512000 \\| 1\\.82e\\+07 \\(-46\\.6 %\\) \\| 7\\.32e\\+06 \\(-33\\.5 %\\) \\| 2\\.48x \\| one pass, not asking ahead \\| 653 \\(597\\) \\| 3\\.68e\\+07 \\(-37\\.5 %\\) \\| 5\\.98e\\+06 \\(-30\\.5 %\\) \\| 6\\.16x \\| flat \\| 410 \\(440\\) \\|")
# Two runs' logs make one table (the frictionless piles compacted, the
# frictional ones static): each law's cells from its own log, in one row.
add_test(NAME bench.cost_table_summary_of_two_runs
  COMMAND bash ${PROJECT_SOURCE_DIR}/bench/cost_against_n.sh --summary
          ${PROJECT_SOURCE_DIR}/bench/cost_against_n.2026-12-24d.log
          ${PROJECT_SOURCE_DIR}/bench/cost_against_n.2026-12-24e.log)
set_tests_properties(bench.cost_table_summary_of_two_runs PROPERTIES PASS_REGULAR_EXPRESSION
  "\\| tiled512000 \\| 1\\.83e\\+07 \\(-46\\.5 %\\) \\| 6\\.81e\\+06 \\(-38\\.0 %\\) \\| 2\\.68x \\| one pass, asking ahead \\| 603 \\(573\\) \\| 3\\.98e\\+07 \\(-33\\.5 %\\) \\| 5\\.92e\\+06 \\(-29\\.7 %\\) \\| 6\\.72x \\| flat \\| 422 \\(417\\) \\|")
# A later run's row replaces the earlier one's whole: rerun granstudy alone,
# it keeps no LAMMPS cell of the run before.
add_test(NAME bench.cost_table_summary_later_row_replaces
  COMMAND bash -c "set -e; d=${CMAKE_CURRENT_BINARY_DIR}/cost_two; mkdir -p \"$d\"; \
      printf '=== tiled512000 mu=0.5 12:00:00\\n  granstudy   N=512000 steps=1000   27.86 s  1.838e+07 particle-steps/s\\n' \
        > \"$d/later.log\"; \
      bash ${PROJECT_SOURCE_DIR}/bench/cost_against_n.sh --summary \
        ${PROJECT_SOURCE_DIR}/bench/cost_against_n.2026-12-24e.log \"$d/later.log\" | grep '^| tiled512000 '")
set_tests_properties(bench.cost_table_summary_later_row_replaces PROPERTIES PASS_REGULAR_EXPRESSION
  "^\\| tiled512000 \\| 1\\.84e\\+07 \\(-46\\.2 %\\) \\| \\| \\| one pass")
add_test(NAME bench.cost_table_steps_must_be_a_count
  COMMAND bash ${PROJECT_SOURCE_DIR}/bench/cost_against_n.sh --steps 1e3 ${CMAKE_CURRENT_BINARY_DIR}/cost_work)
set_tests_properties(bench.cost_table_steps_must_be_a_count PROPERTIES
  PASS_REGULAR_EXPRESSION "--steps needs a positive whole number of steps, not '1e3'")
add_test(NAME bench.cost_table_summary_needs_a_log
  COMMAND bash ${PROJECT_SOURCE_DIR}/bench/cost_against_n.sh --summary ${CMAKE_CURRENT_BINARY_DIR}/no_such.log)
set_tests_properties(bench.cost_table_summary_needs_a_log PROPERTIES
  PASS_REGULAR_EXPRESSION "--summary needs the output of an earlier run")
# Every example of README.md and db/README.md runs as printed (on the quick study's database, the
# fixture below, and the README's own study in a smaller pile) and answers the question it asks.
add_test(NAME cli.readme_examples
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/readme_examples.py ${GS} ${PROJECT_SOURCE_DIR}/README.md
          ${PROJECT_SOURCE_DIR}/db/README.md ${CMAKE_CURRENT_BINARY_DIR}/figure_smoke/tiny.db
          ${CMAKE_CURRENT_BINARY_DIR}/readme_examples)
set_tests_properties(cli.readme_examples PROPERTIES FIXTURES_REQUIRED quick_db)
# cmake --install puts the binary, the docs and the example studies in place, and the installed binary runs.
add_test(NAME build.install
  COMMAND bash -c "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/install' && '${CMAKE_COMMAND}' --install '${PROJECT_BINARY_DIR}' --prefix '${CMAKE_CURRENT_BINARY_DIR}/install' > /dev/null && cd '${CMAKE_CURRENT_BINARY_DIR}/install' && test -x bin/granstudy && test -f share/doc/granstudy/README.md && test -f share/doc/granstudy/model.md && test -f share/doc/granstudy/LICENSE && test -f share/granstudy/studies/quick.json && bin/granstudy run share/granstudy/studies/quick.json --dry-run --db none.db | tail -1")
set_tests_properties(build.install PROPERTIES PASS_REGULAR_EXPRESSION "4 of 4 jobs would run")
# Counts in what granstudy prints agree in number ("1 job", not "1 jobs").
add_test(NAME cli.one_job_is_singular
  COMMAND ${GS} run ${CMAKE_CURRENT_SOURCE_DIR}/data/one_job.json --dry-run --db ${CMAKE_CURRENT_BINARY_DIR}/one_job_none.db)
set_tests_properties(cli.one_job_is_singular PROPERTIES PASS_REGULAR_EXPRESSION "study one: 1 job \\(database.*1 of 1 job would run")
# A job's history and progress: status while running and paused, simulate --log, plot JOB and plot --study.
add_test(NAME run.history_and_progress
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_history.sh ${GS} ${CMAKE_CURRENT_BINARY_DIR}/run_history)
set_tests_properties(run.history_and_progress PROPERTIES TIMEOUT 300)
add_test(NAME run.study_life_cycle
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_life_cycle.sh ${GS} ${CMAKE_CURRENT_BINARY_DIR}/run_life_cycle)
set_tests_properties(run.study_life_cycle PROPERTIES TIMEOUT 300)
# The long studies' estimated_cpu_hours agree with the committed results' measured costs
# (scripts/estimate_cpu_hours.py), and a stale estimate is refused.
add_test(NAME scripts.estimates_current
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/estimates_current.sh ${GS} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/estimates)
set_tests_properties(scripts.estimates_current PROPERTIES PASS_REGULAR_EXPRESSION "estimates current; a stale one refused")
# The estimate's rules against a results file costed by hand: an ended job as it ran, the
# stalls forecast (rate and cost of a stalled job), a continued job out of both.
add_test(NAME scripts.estimate_by_hand
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/estimate_cpu_hours.py ${GS} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/estimate_by_hand)
set_tests_properties(scripts.estimate_by_hand PROPERTIES PASS_REGULAR_EXPRESSION "estimates as by hand")
# docs/reproduction.md's table of verdicts under revision 2 is the committed report's
# (scripts/sync_reproduction_table.py writes it after each regeneration).
add_test(NAME docs.reproduction_table_current
  COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/sync_reproduction_table.py --check)
set_tests_properties(docs.reproduction_table_current PROPERTIES PASS_REGULAR_EXPRESSION "revision-2 column and table of the two scales are the report's, [0-9]+ claims")
# The background queue of the long studies (scripts/background_queue.sh): a dry
# start into an empty directory seeds the revision-2 database from the
# committed snapshots, names its workers and its list (revision 2's, then the
# paper's), and every study of its list has its file.
add_test(NAME scripts.background_queue_dry_run
  COMMAND bash -c "set -e; out=$(GRANSTUDY_QUEUE_DIR='${CMAKE_CURRENT_BINARY_DIR}/queue' GRANSTUDY_QUEUE_WORKERS=2 '${PROJECT_SOURCE_DIR}/scripts/background_queue.sh' start --dry-run); \
    echo \"$out\"; echo \"$out\" | grep -q 'rev2.db from studies/results/rev2.db studies/results/fig7b_tall.db'; \
    echo \"$out\" | grep -q '^worker 2: would start'; \
    echo \"$out\" | grep -q '^queue: rev2.db:rev2_flow_arrest .*paper.db:paper_fig2'; \
    for q in $(echo \"$out\" | sed -n 's/^queue: //p'); do test -f '${PROJECT_SOURCE_DIR}/studies/'\${q#*:}.json || { echo no study file $q; exit 1; }; done; \
    test ! -e '${CMAKE_CURRENT_BINARY_DIR}/queue/rev2.db'")
# (Its checks are the command's exit status: a PASS_REGULAR_EXPRESSION would override it.)
