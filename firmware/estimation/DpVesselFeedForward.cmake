# dp_vessel_feedforward_header(<vessel json> <header out> <namespace>)
#
# The estimator's feed-forward models (horizontal fluid memory, Blendermann wind loads) use the
# vessel's own data. Their one source is the vessel file (sim_host/data/vessels/*.json, format
# "dp-plant vessel 1", produced by sim_host/data/tools/derive_paper_ship.py, every value with its
# source) that the plant also loads. The firmware must not read it at run time, so this function
# turns the needed part into a header of constexpr constants at configure time (CMake
# string(JSON); host and cross builds alike; re-run when the file changes):
#   wind_<key>                      for every {"value": number} member of "wind"
#   memory_<i><j>_order             for the horizontal pairs (i, j in {1, 2, 6}, 1-based DOF)
#   memory_<i><j>_Ar                std::array<double, 16>, row-major, zero-padded to order 4
#   memory_<i><j>_Br, _Cr           std::array<double, 4>, zero-padded
#   memory_<i><j>_Dr
#   memory_pair_count               number of horizontal pairs found
#   vessel_file                     the source path (relative to the project)
# A horizontal pair of order > 4 (the firmware's kMemoryOrder) or a missing wind value stops the
# configure step.
include_guard(GLOBAL)

# Needs dp_write_generated_header() from toolchain/cmake/DpJsonHeader.cmake (included first).
function(dp_vessel_feedforward_header vessel_json header_out namespace)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${vessel_json}")
  file(READ "${vessel_json}" doc)
  string(JSON format GET "${doc}" format)
  if(NOT format STREQUAL "dp-plant vessel 1")
    message(FATAL_ERROR "dp_vessel_feedforward_header: ${vessel_json}: unexpected format '${format}'")
  endif()
  # Two parses of the whole (0.5 MB) document; the rest works on the small sub-documents.
  string(JSON wind GET "${doc}" wind)
  string(JSON memory GET "${doc}" fluid_memory value)
  file(RELATIVE_PATH rel "${PROJECT_SOURCE_DIR}" "${vessel_json}")

  set(body "inline constexpr std::string_view vessel_file = \"${rel}\";\n\n")
  string(APPEND body "// Wind (Blendermann 1994 model data), vessel file member \"wind\".\n")
  string(JSON n LENGTH "${wind}")
  math(EXPR last "${n} - 1")
  foreach(i RANGE ${last})
    string(JSON key MEMBER "${wind}" ${i})
    string(JSON vtype ERROR_VARIABLE err TYPE "${wind}" "${key}" value)
    if(err OR NOT vtype STREQUAL "NUMBER")
      message(FATAL_ERROR "dp_vessel_feedforward_header: ${rel}: wind.${key}.value is not a number")
    endif()
    string(JSON v GET "${wind}" "${key}" value)
    string(MAKE_C_IDENTIFIER "${key}" id)
    string(APPEND body "inline constexpr double wind_${id} = ${v};\n")
  endforeach()

  string(APPEND body "\n// Horizontal fluid-memory pairs (1-based DOF i <- j), vessel file member \"fluid_memory\".\n")
  string(JSON n LENGTH "${memory}")
  math(EXPR last "${n} - 1")
  set(count 0)
  foreach(p RANGE ${last})
    string(JSON pair GET "${memory}" ${p})
    string(JSON pi GET "${pair}" i)
    string(JSON pj GET "${pair}" j)
    if(NOT (pi MATCHES "^[126]$" AND pj MATCHES "^[126]$"))
      continue()
    endif()
    string(JSON order LENGTH "${pair}" Ar)
    if(order GREATER 4 OR order LESS 1)
      message(FATAL_ERROR "dp_vessel_feedforward_header: ${rel}: pair (${pi},${pj}) has order ${order} (firmware supports 1..4)")
    endif()
    math(EXPR olast "${order} - 1")
    set(a "")
    foreach(r RANGE 3)
      foreach(c RANGE 3)
        if(r LESS order AND c LESS order)
          string(JSON v GET "${pair}" Ar ${r} ${c})
        else()
          set(v 0.0)
        endif()
        list(APPEND a "${v}")
      endforeach()
    endforeach()
    set(b "")
    set(cr "")
    foreach(r RANGE 3)
      if(r LESS order)
        string(JSON vb GET "${pair}" Br ${r})
        string(JSON vc GET "${pair}" Cr ${r})
      else()
        set(vb 0.0)
        set(vc 0.0)
      endif()
      list(APPEND b "${vb}")
      list(APPEND cr "${vc}")
    endforeach()
    string(JSON d GET "${pair}" Dr)
    list(JOIN a ", " a)
    list(JOIN b ", " b)
    list(JOIN cr ", " cr)
    set(name "memory_${pi}${pj}")
    string(APPEND body "inline constexpr double ${name}_order = ${order};\n")
    string(APPEND body "inline constexpr std::array<double, 16> ${name}_Ar{${a}};\n")
    string(APPEND body "inline constexpr std::array<double, 4> ${name}_Br{${b}};\n")
    string(APPEND body "inline constexpr std::array<double, 4> ${name}_Cr{${cr}};\n")
    string(APPEND body "inline constexpr double ${name}_Dr = ${d};\n")
    math(EXPR count "${count} + 1")
  endforeach()
  string(APPEND body "inline constexpr std::size_t memory_pair_count = ${count};\n")

  dp_write_generated_header("${header_out}" "${namespace}" "${body}"
    "from ${rel} by dp_vessel_feedforward_header()\n// (firmware/estimation/DpVesselFeedForward.cmake). Do not edit: edit the vessel file.")
endfunction()
