/* main.c -- STUB (replaced by the CLI). */
#include <stdio.h>
int main(void) { fprintf(stderr, "lce: not yet\n"); return 1; }
