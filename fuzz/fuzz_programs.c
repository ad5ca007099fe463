/* Any bytes as the input file of the importers (MSR, UTKinect + label
 * file, generic CSV; a first byte of 240..243: BVH, Azure Kinect JSON,
 * MediaPipe JSON and CSV) and as a sweep spec: the programs' own main()
 * (renamed at compile time), on a file, output to /dev/null. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int import_main(int argc, char **argv);
int sweep_main(int argc, char **argv);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1)
        return 0;
    char dir[64], file[128];
    snprintf(dir, sizeof dir, "/tmp/sodnf_fuzzp_%d", (int)getpid());
    mkdir(dir, 0755);
    int kind = data[0] >= 240 && data[0] <= 243 ? 4 + data[0] - 240 : data[0] % 4;
    const char *names[8] = {"a01_s01_e01_skeleton3D.txt", "joints_s01_e01.txt", "in.csv", "spec.txt",
                            "in.bvh", "in.json", "mp.json", "mp.csv"};
    snprintf(file, sizeof file, "%s/%s", dir, names[kind]);
    FILE *f = fopen(file, "wb");
    fwrite(data + 1, 1, size - 1, f);
    fclose(f);
    if (kind == 1) { /* the label file: the same bytes */
        char lab[128];
        snprintf(lab, sizeof lab, "%s/actionLabel.txt", dir);
        f = fopen(lab, "wb");
        fwrite(data + 1, 1, size - 1, f);
        fclose(f);
    }
    /* the programs report on stderr: keep the fuzzer's output readable */
    FILE *saved = stderr;
    stderr = fopen("/dev/null", "w");
    if (kind == 3) {
        char out[128];
        snprintf(out, sizeof out, "%s/sweep", dir);
        char *argv[] = {"sodnf-sweep", file, "--vectors", "/nonexistent.svec", "--out", out, "--emit", "parallel", NULL};
        FILE *so = stdout;
        stdout = fopen("/dev/null", "w");
        sweep_main(8, argv);
        fclose(stdout);
        stdout = so;
    } else {
        const char *k[8] = {"msr", "utkinect", "csv", "", "bvh", "azure", "mediapipe", "mediapipe"};
        char *argv[] = {"sodnf-import", (char *)k[kind], kind == 1 ? dir : file, "--out", "/dev/null", NULL};
        import_main(5, argv);
    }
    fclose(stderr);
    stderr = saved;
    return 0;
}
