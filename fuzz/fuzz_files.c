/* Any bytes as each file the programs read: config files, checkpoints,
 * vector statistics, centroid CSVs, vector CSVs, label maps. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "csv.h"
#include "sodnf/checkpoint.h"
#include "sodnf/pipeline.h"

static pipeline_t *pl;
static char path[64];

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char err[1024];
    if (!pl) {
        pipeline_params_t p;
        pipeline_params_default(&p);
        p.eng.n_som = 16;
        p.vec.M = 4;
        pl = pipeline_create(&p, err, sizeof err);
        snprintf(path, sizeof path, "/tmp/sodnf_fuzz_%d", (int)getpid());
    }
    if (size < 1)
        return 0;
    FILE *f = fopen(path, "wb");
    fwrite(data + 1, 1, size - 1, f);
    fclose(f);
    switch (data[0] % 6) {
    case 0: {
        pipeline_params_t p;
        pipeline_params_default(&p);
        config_group_t g[PIPELINE_GROUPS];
        pipeline_config_groups(&p, g);
        config_load_file(g, PIPELINE_GROUPS, path, err, sizeof err);
        break;
    }
    case 1:
        checkpoint_load(path, pl, 1, NULL, NULL, err, sizeof err);
        break;
    case 2:
        vector_load_stats(pipeline_vector(pl), path, err, sizeof err);
        break;
    case 3: {
        centroids_t c;
        if (centroids_read(path, &c, err, sizeof err) == 0)
            centroids_free(&c);
        break;
    }
    case 4: {
        vectors_t v;
        if (vectors_read(path, &v, err, sizeof err) == 0)
            vectors_free(&v);
        break;
    }
    default: {
        labelmap_t m;
        if (labelmap_read(path, &m, err, sizeof err) == 0)
            labelmap_free(&m);
        break;
    }
    }
    return 0;
}
