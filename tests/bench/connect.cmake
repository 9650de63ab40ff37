# Microbenchmarks of the connect area: check scopes, nearest neighbours, Cage queries.
list(APPEND REGRASP_BENCH_SOURCES bench_connect.cpp)
