/* test_mesh.c -- placeholder suite; replaced by the module's real tests. */
#include "test.h"

const lce_test_case lce_suite_mesh[] = {{NULL, NULL}};
