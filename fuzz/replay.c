/* Plain driver (no libFuzzer) that runs a fuzz target over files and directories of inputs:
 * the seed corpora run this way in every `make test`, with sanitizers when enabled.
 * usage: replay PATH... ; exit 0 when every input ran (a failing check aborts). */
/* 32-bit hosts (armhf): 64-bit inode numbers make readdir() fail with EOVERFLOW otherwise. */
#define _FILE_OFFSET_BITS 64

#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int run_file(const char *path, unsigned *count)
{
    static uint8_t buf[1 << 20];
    FILE *f = fopen(path, "rb");
    size_t n;
    if (f == NULL) {
        fprintf(stderr, "replay: cannot open %s\n", path);
        return -1;
    }
    n = fread(buf, 1, sizeof(buf), f);
    fclose(f);
    (void)LLVMFuzzerTestOneInput(buf, n);
    /* every prefix too: a cheap way to cover the "packet cut at the end" paths */
    if (n <= 512) {
        size_t k;
        for (k = 0; k < n; k++) {
            (void)LLVMFuzzerTestOneInput(buf, k);
        }
    }
    (*count)++;
    return 0;
}

static int run_path(const char *path, unsigned *count)
{
    struct stat st;
    DIR *d;
    struct dirent *e;
    int rc = 0;
    if (stat(path, &st) != 0) {
        fprintf(stderr, "replay: no such file or directory: %s\n", path);
        return -1;
    }
    if (!S_ISDIR(st.st_mode)) {
        return run_file(path, count);
    }
    d = opendir(path);
    if (d == NULL) {
        return -1;
    }
    while ((e = readdir(d)) != NULL) {
        char sub[4096];
        if (e->d_name[0] == '.') {
            continue;
        }
        snprintf(sub, sizeof(sub), "%s/%s", path, e->d_name);
        if (run_path(sub, count) != 0) {
            rc = -1;
        }
    }
    closedir(d);
    return rc;
}

int main(int argc, char **argv)
{
    unsigned count = 0;
    int i, rc = 0;
    for (i = 1; i < argc; i++) {
        if (run_path(argv[i], &count) != 0) {
            rc = 1;
        }
    }
    printf("replay: %u inputs ran\n", count);
    return rc != 0 || count == 0 ? 1 : 0;
}
