// demcal: the command-line client of demcal-server. See client/cli.h for the commands and exit codes.

#include <unistd.h>

#include <iostream>

#include "client/cli.h"

int main(int argc, char** argv) {
    return demcal::client::run_cli(argc, argv, {std::cout, std::cerr, ::isatty(2) == 1});
}
