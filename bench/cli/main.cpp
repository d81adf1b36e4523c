// cambench: the command-line entry point (design §12): the commands are cli_main's.
#include "cli_main.h"

int main(int argc, char** argv) { return cambench::cli::main_with_args(argc, argv); }
