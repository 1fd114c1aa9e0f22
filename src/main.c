/* main.c -- the program `lce`: everything is in cli.c (so tests can call
 * lce_cli_main in-process). */
#include "lce/scene.h"

int main(int argc, char **argv)
{
    return lce_cli_main(argc, argv);
}
