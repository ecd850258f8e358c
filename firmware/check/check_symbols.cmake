# Fails unless every undefined symbol of LIBRARY (an archive or object) is in
# ALLOWED. Run: cmake -DNM=nm -DLIBRARY=lib.a -DALLOWED="a;b" -P check_symbols.cmake
# This is how the firmware build proves "no heap, no stdio, no exceptions"
# (docs/firmware.md): malloc/free, printf, __cxa_*, _Unwind_* and everything
# else outside the list would appear here as undefined references.
# ALLOWED_PREFIXES (optional): symbols that begin with one of them are allowed
# too: in the sanitizer build (PLUMB_SANITIZE, docs/testing.md) the
# instrumentation's calls into the sanitizers' runtime (__asan_, __ubsan_).
cmake_minimum_required(VERSION 3.25)
foreach(v NM LIBRARY ALLOWED)
  if(NOT DEFINED ${v} OR "${${v}}" STREQUAL "")
    message(FATAL_ERROR "check_symbols.cmake: ${v} is not given")
  endif()
endforeach()
execute_process(COMMAND ${NM} -u ${LIBRARY} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${NM} -u ${LIBRARY} failed (${rc}): ${err}")
endif()
string(REPLACE "\n" ";" lines "${out}")
set(undefined "")
foreach(line IN LISTS lines)
  # "                 U atan2f" (archives also list "member.o:" headers and blank lines)
  if(line MATCHES "^[ \t]*[Uw][ \t]+([^ \t]+)[ \t]*$")
    list(APPEND undefined ${CMAKE_MATCH_1})
  endif()
endforeach()
list(REMOVE_DUPLICATES undefined)
set(forbidden "")
foreach(s IN LISTS undefined)
  set(prefixed OFF)
  foreach(p IN LISTS ALLOWED_PREFIXES)
    string(FIND "${s}" "${p}" at)
    if(at EQUAL 0)
      set(prefixed ON)
    endif()
  endforeach()
  if(NOT s IN_LIST ALLOWED AND NOT prefixed)
    list(APPEND forbidden ${s})
  endif()
endforeach()
list(JOIN undefined " " undefined_text)
if(forbidden)
  foreach(s IN LISTS forbidden)
    message("FORBIDDEN ${s}")  # one unwrapped line per symbol, for the tests' regular expressions
  endforeach()
  list(JOIN forbidden " " forbidden_text)
  message(FATAL_ERROR "${LIBRARY}: forbidden undefined symbols: ${forbidden_text} (allowed: ${ALLOWED})")
endif()
message(STATUS "${LIBRARY}: undefined symbols ${undefined_text}: all allowed")
