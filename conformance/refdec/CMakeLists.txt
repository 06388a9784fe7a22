# The reference decoder links Draco only: none of the production decoder's
# code (it must not see bitstream/ or codec/, so it gets no include root).
add_executable(refdec refdec.cc)
target_link_libraries(refdec PRIVATE draco::draco)
