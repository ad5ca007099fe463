// Helpers for the C++ tests of the OpenCV programs: where the programs
// are, a temporary directory as cmocka group fixtures, running a command.
// Include before cmocka (its macros clash with the C++ library).
#ifndef SODNF_TEST_CXXTESTUTIL_H
#define SODNF_TEST_CXXTESTUTIL_H
#include <cstdlib>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

static std::string bin(const char *name)
{
    const char *b = std::getenv("SODNF_BIN");
    return std::string(b ? b : "build/bin") + "/" + name;
}

static std::string dir;

static int setup(void **)
{
    char d[] = "/tmp/sodnf_cxx_XXXXXX";
    if (!mkdtemp(d))
        return -1;
    dir = d;
    return 0;
}

static int teardown(void **) { return std::system(("rm -rf " + dir).c_str()) == 0 ? 0 : -1; }

static int run(const std::string &cmd)
{
    int r = std::system(cmd.c_str());
    return WIFEXITED(r) ? WEXITSTATUS(r) : -1;
}

#endif
