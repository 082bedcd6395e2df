/* fuzz_replay.c - run the committed fuzz corpus (tests/can/corpus/) through the
 * fuzz target as an ordinary test (plain, ASan/UBSan and -m32 builds). */
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ms_test.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define CORPUS "tests/can/corpus"

static void test_corpus_replays(void)
{
    DIR *d = opendir(CORPUS);
    MS_CHECK_MSG(d != NULL, "cannot open %s (run from the repository root)", CORPUS);
    if (!d)
        return;
    unsigned n = 0;
    struct dirent *e;
    static uint8_t buf[1 << 16];
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.')
            continue;
        char path[512];
        snprintf(path, sizeof path, "%s/%s", CORPUS, e->d_name);
        FILE *f = fopen(path, "rb");
        if (!f)
            continue;
        size_t len = fread(buf, 1, sizeof buf, f);
        fclose(f);
        LLVMFuzzerTestOneInput(buf, len);  /* aborts on a violated property */
        n++;
    }
    closedir(d);
    MS_CHECK_MSG(n >= 5, "only %u corpus files", n);
}

int main(void)
{
    MS_RUN(test_corpus_replays);
    return ms_test_finish();
}
