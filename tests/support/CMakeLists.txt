#Test support : the allocation counter replaces the global operator new / delete of a test
#binary, so a test can prove that the run phase allocates nothing.
add_library(dp_alloc_counter STATIC alloc_counter.cpp)
    target_include_directories(dp_alloc_counter PUBLIC "${PROJECT_SOURCE_DIR}")
        target_link_libraries(dp_alloc_counter PRIVATE dp_warnings)

# DBC reader used to check the codec table against firmware/protocol/dp_can.dbc.
add_library(dp_dbc_parser STATIC dbc_parser.cpp)
target_include_directories(dp_dbc_parser PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(dp_dbc_parser PRIVATE dp_warnings)
