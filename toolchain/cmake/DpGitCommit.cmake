# dp_git_commit(<out_var> <source_dir> [DIRTY]): "g<12 hex digits>" of the checkout's HEAD
# (".dirty" appended with DIRTY when tracked files have uncommitted changes), "unknown" outside
# a git checkout. The one lookup of the build version (DpVersionWrite.cmake, at every build) and
# the package version (DpPackage.cmake, at configure time). Works in script mode (cmake -P).
include_guard(GLOBAL)

function(dp_git_commit out_var source_dir)
  set(commit "unknown")
  list(FIND ARGN DIRTY dirty_arg)  # not IN_LIST: script mode (cmake -P) runs without policies
  find_package(Git QUIET)
  if(GIT_FOUND AND EXISTS "${source_dir}/.git")
    execute_process(COMMAND "${GIT_EXECUTABLE}" -C "${source_dir}" rev-parse --short=12 HEAD
                    OUTPUT_VARIABLE sha OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc
                    ERROR_QUIET)
    if(rc EQUAL 0 AND sha)
      set(commit "g${sha}")
      if(dirty_arg GREATER -1)
        execute_process(COMMAND "${GIT_EXECUTABLE}" -C "${source_dir}" status --porcelain
                                --untracked-files=no
                        OUTPUT_VARIABLE changes OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
        if(changes)
          string(APPEND commit ".dirty")
        endif()
      endif()
    endif()
  endif()
  set(${out_var} "${commit}" PARENT_SCOPE)
endfunction()
