# One GoogleTest executable per layer; GUI tests carry the label "gui" (run under xvfb-run).
add_subdirectory(sim)
add_subdirectory(control)
add_subdirectory(adaptation)
add_subdirectory(app)
add_subdirectory(slurm)
add_subdirectory(gui)
add_subdirectory(bench)
add_subdirectory(fuzz)
