/* msh2lce.c -- STUB (replaced by the converter). */
#include <stdio.h>
int main(void) { fprintf(stderr, "msh2lce: not yet\n"); return 1; }
