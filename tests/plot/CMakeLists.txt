# plot tests (PNG figures with cairo): one program per behaviour.
r2i2_test(test_plot_lines LABEL unit SOURCES test_plot_lines.c)
r2i2_test(test_plot_mesh LABEL unit SOURCES test_plot_mesh.c)
r2i2_test(test_plot_stack LABEL unit SOURCES test_plot_stack.c)
r2i2_test(test_plot_surface LABEL unit SOURCES test_plot_surface.c)
