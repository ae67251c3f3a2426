# Every SIMD path of the one binary gives the same bits, and the same bits as
# the engine before the force law was batched and vectorized (the scalar
# pair-at-a-time loop of commit 8da53a6): each case's final dump (%.17g, every
# position and velocity) has the MD5 that engine wrote. Paths this CPU lacks
# are reported and left out; sse2 always runs. (hertz_mu05's MD5 is of the
# engine since the Hertzian damping became (delta R_eff)^(1/4) and the Hertz
# time step dt_factor k_n^(-2/5): the pre-SIMD engine had the old damping and
# dt; every path agreed on each. Since Hertz's default gamma_t is gamma_n
# sqrt(k_t/k_n), hertz_mu05 sets gamma_t = 0, the default it was written with,
# and hertz_mu05_default_gamma_t's MD5 is of the engine that brought that default.
# The *_wide cases, a pile wider than it is tall whose grains are sorted in
# sheets, have the MD5s of arithmetic revision 2, which brought the sheets:
# revision 1 wrote ccced418... (mu 0.5) and 5e50e6d2... (mu 0); every path
# agreed on each. The other cases' piles are taller than wide: revision 1's bits.)
#   cmake -DGS=path/to/granstudy -DDIR=scratch -P simd_paths_same_bits.cmake
set(common --set N=400 --set Lx=6 --set Ly=6 --set phi_i=0.2 --steps 60000
           --set bulk_bottom=1 --set bulk_top=1 --quiet)
# name | extra parameters (,-separated) | MD5 of the pre-SIMD engine's dump
set(cases
  "hooke_mu05|--set,mu=0.5|dc097e789e9f49107ed3fdbbe1467674"
  "hooke_mu0_fast_path|--set,mu=0|16ac32290f0fede09c745b04b4a7b6da"
  "hooke_mu0_general_path|--set,mu=0,--set,fast_path=false|16ac32290f0fede09c745b04b4a7b6da"
  "hertz_mu05|--set,mu=0.5,--set,contact=hertz,--set,gamma_t=0|19f0e1d206b7af92ce699826672cab71"
  "hertz_mu05_default_gamma_t|--set,mu=0.5,--set,contact=hertz|28eb8b8c9f5e93dc1627ad4c3f43dc13"
  "hooke_gamma_t|--set,mu=0.3,--set,gamma_t=20,--set,kn=2e6|c44a66b318b5b602fa000fbc8f4bf500"
  "hooke_mu05_wide|--set,mu=0.5,--set,Lx=12,--set,Ly=12|96e3c21b508713b73b1aa27c77e21d2b"
  "hooke_mu0_wide|--set,mu=0,--set,Lx=12,--set,Ly=12|06de1694edf55d8c7096310580c5150b")
file(MAKE_DIRECTORY ${DIR})
set(ran 0)
foreach(path sse2 avx2 avx512)
  foreach(c IN LISTS cases)
    string(REPLACE "|" ";" parts "${c}")
    list(GET parts 0 name)
    list(GET parts -1 golden)
    list(GET parts 1 extra)
    string(REPLACE "," ";" extra "${extra}")
    set(dump ${DIR}/${name}_${path}.dump)
    file(REMOVE ${dump})
    execute_process(COMMAND ${CMAKE_COMMAND} -E env GRANSTUDY_SIMD=${path} ${GS} simulate ${common} ${extra} --dump ${dump}
                    RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
    if(err MATCHES "does not support")
      message(STATUS "${path}: not on this CPU, left out")
      break()
    endif()
    if(NOT EXISTS ${dump})
      message(FATAL_ERROR "${name} on ${path}: no dump written (exit ${rc}): ${err}")
    endif()
    file(MD5 ${dump} md5)
    if(NOT md5 STREQUAL golden)
      message(FATAL_ERROR "${name} on ${path}: final state differs from the scalar engine's (MD5 ${md5}, expected ${golden})")
    endif()
    message(STATUS "${name} on ${path}: same bits")
    math(EXPR ran "${ran} + 1")
  endforeach()
endforeach()
if(ran LESS 5)
  message(FATAL_ERROR "only ${ran} cases ran")
endif()
