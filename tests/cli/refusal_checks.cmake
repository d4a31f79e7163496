# What run_bad.cmake and tests/bad_inputs/run_bad_mesh.cmake both check of a program that must
# refuse its input (included by them, cmake -P):
#   icetraj_check_refusal(RC TEXT EXPECTS PROBLEMS)  appends to the list PROBLEMS: an exit that is
#       not a plain error (a crash or timeout, status 0, a signal), and each fragment of the list
#       EXPECTS that TEXT (plain text, not a regular expression) does not contain
#   icetraj_report_problems(PROBLEMS WHAT)           fails with the list, if any
function(icetraj_check_refusal _icr_rc _icr_text _icr_expects_var _icr_problems_var)
  # (parameter names that no caller uses: the list variables are read by name from the caller)
  set(_p ${${_icr_problems_var}})
  if(NOT "${_icr_rc}" MATCHES "^[0-9]+$")
    list(APPEND _p "did not exit normally (${_icr_rc}): a crash or a timeout")
  elseif("${_icr_rc}" EQUAL 0)
    list(APPEND _p "exited with status 0: the input was accepted")
  elseif("${_icr_rc}" GREATER_EQUAL 128)
    list(APPEND _p "exit status ${_icr_rc} >= 128: killed by a signal")
  endif()
  foreach(_e IN LISTS ${_icr_expects_var})
    string(FIND "${_icr_text}" "${_e}" _pos)
    if(_pos LESS 0)
      list(APPEND _p "the message does not contain \"${_e}\"")
    endif()
  endforeach()
  set(${_icr_problems_var} "${_p}" PARENT_SCOPE)
endfunction()

function(icetraj_report_problems _icr_problems _icr_what)
  if(_icr_problems)
    string(REPLACE ";" "\n  " _p "${_icr_problems}")
    message(FATAL_ERROR "${_icr_what} not refused properly:\n  ${_p}")
  endif()
endfunction()
