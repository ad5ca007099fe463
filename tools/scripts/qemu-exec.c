/* make cross-test's stand-in for a target program: installed under each
 * program's name, it execs qemu-user on BUILD/bin/<that name> with the
 * sysroot's libraries. A compiled wrapper rather than a #!/bin/sh one:
 * dash reads a script through a descriptor it first moves to 10 or above,
 * so under `ulimit -n` 10 or less the script failed before the program
 * started, and a test that lowers the limit until the program itself runs
 * short (the daemon's checkpoint) could never reach it. This one opens
 * nothing. Built by the host's cc with QEMU, QEMU_L, LIBS and TARGET_BIN
 * given as string macros. */
#define _POSIX_C_SOURCE 200809L
#include <libgen.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

int main(int argc, char **argv)
{
    static char self[4096], target[4096 + sizeof TARGET_BIN + 2];
    static char *args[4096];
    if (argc < 1 || argc > 4096 - 8 || strlen(argv[0]) >= sizeof self)
        return 127;
    strcpy(self, argv[0]);
    snprintf(target, sizeof target, "%s/%s", TARGET_BIN, basename(self));
    int n = 0;
    args[n++] = QEMU;
    args[n++] = "-L";
    args[n++] = QEMU_L;
    args[n++] = "-E";
    args[n++] = "LD_LIBRARY_PATH=" LIBS;
    args[n++] = target;
    for (int i = 1; i < argc; i++)
        args[n++] = argv[i];
    args[n] = NULL;
    execvp(QEMU, args);
    perror(QEMU);
    return 127;
}
