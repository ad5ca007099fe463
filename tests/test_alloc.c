/*
 * Nothing is allocated after create: this program replaces malloc, calloc,
 * realloc, free and the aligned allocators (the dynamic linker resolves
 * every caller to these, FFTW's included) and counts the calls made during
 * many presentations. Built without sanitizers, which replace them too.
 */
#define _GNU_SOURCE
#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include "sodnf/sodnf.h"
#include "sodnf/pipeline.h"
#include "sodnf/lcm/node.h"
#include "fk.h"
#include "toolutil.h"

#include <sys/stat.h>
#include <sys/wait.h>
#include "sodnf/offline/synth.h"

extern void *__libc_malloc(size_t);
extern void *__libc_calloc(size_t, size_t);
extern void *__libc_realloc(void *, size_t);
extern void __libc_free(void *);
extern void *__libc_memalign(size_t, size_t);

static long calls;
static int counting;

void *malloc(size_t n)
{
    calls += counting;
    return __libc_malloc(n);
}
void *calloc(size_t a, size_t b)
{
    calls += counting;
    return __libc_calloc(a, b);
}
void *realloc(void *p, size_t n)
{
    calls += counting;
    return __libc_realloc(p, n);
}
void free(void *p)
{
    calls += counting && p;
    __libc_free(p);
}
void *aligned_alloc(size_t al, size_t n)
{
    calls += counting;
    return __libc_memalign(al, n);
}
int posix_memalign(void **out, size_t al, size_t n)
{
    calls += counting;
    *out = __libc_memalign(al, n);
    return *out ? 0 : 12;
}
void *memalign(size_t al, size_t n)
{
    calls += counting;
    return __libc_memalign(al, n);
}

static void run(sodnf_params_t *p, int presentations)
{
    char err[256];
    long before = calls;
    sodnf_t *s = sodnf_create(p, err, sizeof err);
    assert_non_null(s);
    sodnf_rng_t r;
    sodnf_rng_seed(&r, 1);
    float *protos = malloc(sizeof(float) * 3 * p->n_obs), *x = malloc(sizeof(float) * p->n_obs);
    sodnf_synth_prototypes(protos, 3, p->n_obs, &r);
    counting = 1;
    int ignited = 0;
    for (int t = 0; t < presentations; t++) {
        sodnf_synth_sample(protos + (t % 3) * p->n_obs, p->n_obs, 0.4, &r, x);
        sodnf_peak_t c;
        sodnf_present(s, x, &c);
        ignited += c.region_length > 0;
    }
    counting = 0;
    assert_true(ignited > 0); /* the active-column paths ran */
    free(protos);
    free(x);
    sodnf_destroy(s);
    assert_int_equal(calls - before, 0);
}

static void test_no_alloc_default(void **state)
{
    (void)state;
    sodnf_params_t p;
    sodnf_params_default(&p);
    run(&p, 40);
}

static void test_no_alloc_extensions_and_noise(void **state)
{
    (void)state;
    sodnf_params_t p;
    sodnf_params_default(&p);
    p.n_som = 256;
    p.n_obs = 350;
    p.q = 0.05;
    p.init = SODNF_INIT_GAUSSIAN;
    p.anneal_sigma = p.anneal_lr = 1;
    p.T_anneal = 20; /* the kernel is recomputed during the run */
    run(&p, 40);
    /* the open-ended extensions, both engines: the use, rates and drive
     * tilt live in buffers made at create */
    p.use_anneal = 5;
    p.recruit = 0.1;
    p.engine = SODNF_ENGINE_DIRECT;
    run(&p, 40);
    p.engine = SODNF_ENGINE_GRAM;
    run(&p, 40);
}

/* The pipeline's presentation path, the online places included, and the
 * same under adapt 0 (recognition): vectors (both arms, some with an arm
 * not seen), engine, places, nothing allocated. Small ring and window so that places form and the window
 * wraps within the run. */
static void test_no_alloc_pipeline_with_places(void **state)
{
    (void)state;
    for (int adapt = 1; adapt >= 0; adapt--) {
        sodnf_pipeline_params_t p;
        sodnf_pipeline_params_default(&p);
        p.eng.n_som = 256;
        p.places.window = 16;
        p.opts.adapt = adapt;
        char err[256];
        sodnf_pipeline_t *pl = sodnf_pipeline_create(&p, err, sizeof err);
        assert_non_null(pl);
        int n = sodnf_pipeline_params(pl)->eng.n_obs;
        sodnf_rng_t r;
        sodnf_rng_seed(&r, 2);
        float *protos = malloc(sizeof(float) * 3 * (size_t)n), *x = malloc(sizeof(float) * (size_t)n);
        double *raw = malloc(sizeof(double) * (size_t)n);
        sodnf_synth_prototypes(protos, 3, n, &r);
        long before = calls;
        counting = 1;
        int placed = 0;
        for (int t = 0; t < 60; t++) {
            sodnf_synth_sample(protos + (t % 3) * n, n, 0.3, &r, x);
            for (int i = 0; i < n; i++) /* every fifth: the left arm not seen (both arms read) */
                raw[i] = t % 5 == 4 && i >= n / 2 ? NAN : x[i];
            sodnf_pipeline_out_t o;
            assert_int_equal(sodnf_pipeline_raw(pl, raw, "x", t, &o), 0);
            placed += o.place >= 0;
        }
        counting = 0;
        assert_int_equal(calls - before, 0);
        if (adapt)
            assert_true(placed > 0); /* the places' update paths ran */
        free(protos);
        free(x);
        free(raw);
        sodnf_pipeline_destroy(pl);
    }
}

/* The daemon's frame path with checkpoints: every presentation saves (a
 * forked writer, in the background), and the daemon process allocates
 * nothing for it, nor for the frames, markers, presentations, places,
 * partial reads (predictions, on by default) and outputs around it. The log's events are read into memory first (the
 * reader allocates); the outputs go to an event log. */
static void test_no_alloc_daemon_saving(void **state)
{
    (void)state;
    char dir[64], in[128], outp[128], ck[128], err[512];
    tmpdir(dir, sizeof dir);
    snprintf(in, sizeof in, "%s/in.lcmlog", dir);
    snprintf(outp, sizeof outp, "%s/out.lcmlog", dir);
    snprintf(ck, sizeof ck, "%s/s.ck", dir);
    int n = write_class_log(in, 3, 8, 3, 0.2);
    lcm_eventlog_t *log = lcm_eventlog_create(in, "r");
    lcm_eventlog_event_t *ev[4096];
    int ne = 0;
    while (ne < 4096 && (ev[ne] = lcm_eventlog_read_next_event(log)))
        ne++;
    lcm_eventlog_destroy(log);
    sodnf_node_opts_t o;
    sodnf_pipeline_params_t p;
    sodnf_node_opts_default(&o);
    sodnf_pipeline_params_default(&p);
    p.eng.n_som = 256;
    snprintf(o.checkpoint, sizeof o.checkpoint, "%s", ck);
    o.checkpoint_every = 1;
    lcm_eventlog_t *out = lcm_eventlog_create(outp, "w");
    sodnf_node_t *d = sodnf_node_create(&o, &p, NULL, out, 1, err, sizeof err);
    assert_non_null(d);
    /* the first event outside the count: stdio's output buffer is made at the first write */
    sodnf_node_handle(d, ev[0]->channel, ev[0]->data, ev[0]->datalen);
    long before = calls;
    counting = 1;
    for (int i = 1; i < ne; i++)
        sodnf_node_handle(d, ev[i]->channel, ev[i]->data, ev[i]->datalen);
    counting = 0;
    long during = calls - before;
    sodnf_node_finish(d, 0);
    assert_true(sodnf_node_count(d, SODNF_NODE_CHECKPOINTS) + sodnf_node_count(d, SODNF_NODE_CHECKPOINT_FAILED) > 0);
    assert_int_equal(sodnf_node_count(d, SODNF_NODE_CHECKPOINT_FAILED), 0);
    assert_true(sodnf_node_predictions(d) > 0); /* the partial reads ran, counted above */
    sodnf_node_destroy(d);
    lcm_eventlog_destroy(out);
    struct stat st;
    assert_int_equal(stat(ck, &st), 0); /* the background writer wrote it */
    for (int i = 0; i < ne; i++)
        lcm_eventlog_free_event(ev[i]);
    rmtree(dir);
    print_message("%d demonstrations, a checkpoint after each\n", n);
    assert_int_equal(during, 0);
}

/* The counter itself works: an allocation while counting is seen. */
static void test_counter_sees_allocations(void **state)
{
    (void)state;
    long before = calls;
    counting = 1;
    void *volatile p = malloc(16);
    free(p);
    counting = 0;
    assert_int_equal(calls - before, 2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_counter_sees_allocations),
        cmocka_unit_test(test_no_alloc_default),
        cmocka_unit_test(test_no_alloc_extensions_and_noise),
        cmocka_unit_test(test_no_alloc_pipeline_with_places),
        cmocka_unit_test(test_no_alloc_daemon_saving),
    };
    return cmocka_run_group_tests_name("alloc", tests, NULL, NULL);
}
