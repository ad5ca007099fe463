#include "testutil.h"

#include <sys/resource.h>
#include <unistd.h>

#include "sodnf/error.h"

#include <stdio.h>
#include <sys/stat.h>

#include "fk.h"
#include "sodnf/checkpoint.h"
#include "sodnf/hash.h"
#include "toolutil.h"

static sodnf_pipeline_t *make_side(int n_som, double k_bp, int side)
{
    sodnf_pipeline_params_t p;
    sodnf_pipeline_params_default(&p);
    p.arm.side = side;
    p.eng.n_som = n_som;
    p.eng.k_bp = k_bp;
    p.eng.q = 0.02; /* noise on, so the RNG state matters */
    char err[256];
    sodnf_pipeline_t *pl = sodnf_pipeline_create(&p, err, sizeof err);
    if (!pl)
        fail_msg("%s", err);
    return pl;
}

static sodnf_pipeline_t *make(int n_som, double k_bp) { return make_side(n_som, k_bp, SODNF_ARM_RIGHT); }

/* Feed a log's events into pl, up to max_demos demonstrations (0: all).
 * Each presented demonstration's weighted position, place and place
 * distance go to out, place, dist (any may be NULL). Returns how many. */
static int feed_rec(sodnf_pipeline_t *pl, const char *path, int max_demos, double *out, int32_t *place,
                    double *dist)
{
    lcm_eventlog_t *log = lcm_eventlog_create(path, "r");
    lcm_eventlog_event_t *ev;
    int n = 0, demos = 0;
    while ((ev = lcm_eventlog_read_next_event(log))) {
        sodnf_pipeline_out_t o;
        if (!strcmp(ev->channel, SODNF_MSG_CH_SKELETON)) {
            sodnf_joints_frame_t f;
            sodnf_msg_decode_frame(ev->data, ev->datalen, &f);
            sodnf_pipeline_frame(pl, &f, &o);
        } else {
            int64_t ut, body;
            int e;
            char label[64];
            sodnf_msg_decode_marker(ev->data, ev->datalen, &ut, &body, &e, label, sizeof label);
            sodnf_pipeline_marker(pl, ut, body, e, label, &o);
        }
        lcm_eventlog_free_event(ev);
        if (o.presented) {
            if (out)
                out[n] = o.centroid.weighted;
            if (place)
                place[n] = o.place;
            if (dist)
                dist[n] = o.place_distance;
            n++;
        }
        if (o.demo && ++demos == max_demos)
            break;
    }
    lcm_eventlog_destroy(log);
    return n;
}

static int feed(sodnf_pipeline_t *pl, const char *path, int max_demos, double *out)
{
    return feed_rec(pl, path, max_demos, out, NULL, NULL);
}

/* Feed the whole log after skipping what pl's checkpoint holds, recording
 * each presentation's place and place distance. */
static int feed_places(sodnf_pipeline_t *pl, const char *path, int skip_demos, int32_t *place, double *dist)
{
    sodnf_pipeline_skip(pl, skip_demos);
    return feed_rec(pl, path, 0, NULL, place, dist);
}

static void weights(sodnf_pipeline_t *pl, float *w)
{
    sodnf_sol_get_weights(sodnf_sol(sodnf_pipeline_engine(pl)), w);
}

static char dir[64], logp[128], ck[128];

/* The novelty references of two pipelines hold the same reads in the
 * same order (their saved bytes are equal). */
static void same_reference(sodnf_pipeline_t *a, sodnf_pipeline_t *b)
{
    static unsigned char sa[8 + 8 * SODNF_NOVELTY_WINDOW_MAX], sb[sizeof sa];
    sodnf_novelty_t *na = sodnf_pipeline_novelty(a), *nb = sodnf_pipeline_novelty(b);
    assert_int_equal(sodnf_novelty_state_size(na), sodnf_novelty_state_size(nb));
    sodnf_novelty_state_get(na, sa);
    sodnf_novelty_state_get(nb, sb);
    assert_memory_equal(sa, sb, sodnf_novelty_state_size(na));
}

/* a learnt the log's first 8 demonstrations (their centres in c1) and b
 * holds a's checkpoint of them: both go on over the rest of the log bit
 * for bit alike (b skips what it holds), centres and weights (wbytes of
 * scratch each in w1, w2). */
static void go_on_alike(sodnf_pipeline_t *a, sodnf_pipeline_t *b, double *c1, double *c2, float *w1, float *w2,
                        size_t wbytes)
{
    sodnf_pipeline_skip(a, 8);
    int n1 = 8 + feed(a, logp, 0, c1 + 8);
    sodnf_pipeline_skip(b, 8);
    int n2 = feed(b, logp, 0, c2);
    assert_int_equal(n1, 18);
    assert_int_equal(n2, 10);
    assert_memory_equal(c1 + 8, c2, sizeof(double) * 10);
    assert_true(wbytes >= sizeof(float) * (size_t)sodnf_pipeline_params(a)->eng.n_obs * 600);
    weights(a, w1);
    weights(b, w2);
    assert_memory_equal(w1, w2, wbytes);
}

static int setup(void **state)
{
    (void)state;
    tmpdir(dir, sizeof dir);
    snprintf(logp, sizeof logp, "%s/in.lcmlog", dir);
    snprintf(ck, sizeof ck, "%s/state.ck", dir);
    write_class_log(logp, 3, 6, 11, 0.3);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    rmtree(dir);
    return 0;
}

static void test_round_trip_continues_identically(void **state)
{
    (void)state;
    char err[512];
    static float w1[600 * 200], w2[600 * 200];
    double c1[64], c2[64];
    sodnf_pipeline_t *a = make(600, 0.7);
    int n1 = feed(a, logp, 8, c1);
    assert_true(n1 == 8);
    uint64_t extra[3] = {1, 2, 3}, back[3] = {0};
    assert_int_equal(sodnf_checkpoint_save(ck, a, extra, 3, err, sizeof err), 0);
    sodnf_pipeline_t *b = make(600, 0.7);
    int nx = 3;
    assert_int_equal(sodnf_checkpoint_load(ck, b, 1, back, &nx, err, sizeof err), 0);
    assert_int_equal(nx, 3);
    assert_memory_equal(extra, back, sizeof extra);
    weights(a, w1);
    weights(b, w2);
    assert_memory_equal(w1, w2, sizeof w1);
    assert_memory_equal(sodnf_rng(sodnf_pipeline_engine(a)), sodnf_rng(sodnf_pipeline_engine(b)), sizeof(sodnf_rng_t));
    assert_int_equal(sodnf_presentations(sodnf_pipeline_engine(b)), 8);
    assert_int_equal(sodnf_pipeline_demo_index(b), 8);
    assert_int_equal(sodnf_pipeline_count(b, SODNF_PIPE_PRESENTATIONS), 8);
    assert_int_equal(sodnf_novelty_reads(sodnf_pipeline_novelty(b)), 8);
    same_reference(a, b);
    /* both continue on the same new input bit for bit (b skips what it
     * holds): a run that saved its checkpoint after 8 demonstrations, as
     * the daemon does every checkpoint_every, and one resumed from it */
    sodnf_pipeline_destroy(a);
    a = make(600, 0.7);
    n1 = feed(a, logp, 8, c1);
    char ck2[160];
    snprintf(ck2, sizeof ck2, "%s/other.ck", dir);
    assert_int_equal(sodnf_checkpoint_save(ck2, a, NULL, 0, err, sizeof err), 0);
    go_on_alike(a, b, c1, c2, w1, w2, sizeof w1);
    same_reference(a, b);
    sodnf_pipeline_destroy(a);
    sodnf_pipeline_destroy(b);
}

/* The places are part of what is learnt: a run resumed from a checkpoint
 * gives every later presentation the same place and novelty, bit for bit,
 * as the run that saved it; and the table itself is the same. */
static void test_places_resume_identically(void **state)
{
    (void)state;
    char err[512];
    int32_t pa[64], pb[64];
    double na[64], nb[64];
    sodnf_pipeline_t *a = make(600, 0.7);
    double c[64];
    assert_int_equal(feed(a, logp, 12, c), 12);
    assert_true(sodnf_places_count(sodnf_pipeline_places(a)) > 0);
    assert_int_equal(sodnf_checkpoint_save(ck, a, NULL, 0, err, sizeof err), 0);
    sodnf_pipeline_t *b = make(600, 0.7);
    assert_int_equal(sodnf_checkpoint_load(ck, b, 1, NULL, NULL, err, sizeof err), 0);
    sodnf_places_t *qa = sodnf_pipeline_places(a), *qb = sodnf_pipeline_places(b);
    assert_int_equal(sodnf_places_count(qa), sodnf_places_count(qb));
    assert_memory_equal(sodnf_places_table(qa), sodnf_places_table(qb), sizeof(sodnf_place_t) * (size_t)sodnf_places_count(qa));
    /* a goes on with the rest of the log; b reads it all, skipping 12 */
    sodnf_pipeline_destroy(a);
    a = make(600, 0.7);
    feed(a, logp, 12, c);
    int n1 = feed_places(a, logp, 12, pa, na), n2 = feed_places(b, logp, 12, pb, nb);
    assert_int_equal(n1, 18 - 12); /* the log holds 3 x 6 demonstrations */
    assert_int_equal(n2, n1);
    assert_memory_equal(pa, pb, sizeof(int32_t) * (size_t)n1);
    assert_memory_equal(na, nb, sizeof(double) * (size_t)n1);
    int known = 0;
    for (int i = 0; i < n1; i++)
        known += pa[i] >= 0;
    assert_true(known > 0);
    sodnf_pipeline_destroy(a);
    sodnf_pipeline_destroy(b);
}

/* Saving changes nothing of what is learnt: a run that saves after every
 * presentation and one that never saves give the same centroids and
 * weights, bit for bit, with either engine (the gram engine's G goes into
 * the file as it is; refresh sweeps of 5 presentations run inside), and a
 * run resumed from any of those checkpoints goes on identically. */
static void test_saving_changes_nothing(void **state)
{
    (void)state;
    for (int gram = 0; gram < 2; gram++) {
        sodnf_pipeline_params_t p;
        sodnf_pipeline_params_default(&p);
        p.eng.n_som = 600;
        p.eng.q = 0.02;
        p.eng.engine = gram ? SODNF_ENGINE_GRAM : SODNF_ENGINE_DIRECT;
        p.eng.gram_refresh = 5;
        char err[512];
        sodnf_pipeline_t *a = sodnf_pipeline_create(&p, err, sizeof err), *b = sodnf_pipeline_create(&p, err, sizeof err);
        assert_non_null(a);
        assert_non_null(b);
        double ca[64], cb[64];
        int na = 0;
        /* a: one demonstration at a time, saving after each */
        for (int k = 1; k <= 18; k++) {
            sodnf_pipeline_destroy(a);
            a = sodnf_pipeline_create(&p, err, sizeof err);
            if (k > 1)
                assert_int_equal(sodnf_checkpoint_load(ck, a, 1, NULL, NULL, err, sizeof err), 0);
            sodnf_pipeline_skip(a, k - 1);
            double c[64];
            int n = feed(a, logp, k, c);
            assert_int_equal(n, 1);
            ca[na++] = c[0];
            assert_int_equal(sodnf_checkpoint_save(ck, a, NULL, 0, err, sizeof err), 0);
        }
        int nb = feed(b, logp, 0, cb);
        assert_int_equal(nb, 18);
        assert_memory_equal(ca, cb, sizeof(double) * 18);
        static float w1[600 * 200], w2[600 * 200];
        weights(a, w1);
        weights(b, w2);
        assert_memory_equal(w1, w2, sizeof(float) * 600 * 150);
        if (gram)
            assert_true(sodnf_sol_gram_state_size(sodnf_sol(sodnf_pipeline_engine(a))) > 0);
        sodnf_pipeline_destroy(a);
        sodnf_pipeline_destroy(b);
    }
}

/* A checkpoint of the release before places (version 1: no places part)
 * still loads, with an empty place table that the next presentations fill. */
static void test_version1_checkpoint_loads(void **state)
{
    (void)state;
    char err[512], v1[160];
    snprintf(v1, sizeof v1, "%s/v1.ck", dir);
    sodnf_pipeline_t *a = make(600, 0.7);
    double c[64];
    feed(a, logp, 8, c);
    assert_int_equal(sodnf_checkpoint_save(ck, a, NULL, 0, err, sizeof err), 0);
    /* version 1 is version 4 without the novelty, places, use and G parts */
    struct stat st;
    assert_int_equal(stat(ck, &st), 0);
    size_t n = (size_t)st.st_size, plen = sodnf_places_state_size(sodnf_pipeline_places(a));
    size_t glen = sodnf_sol_gram_state_size(sodnf_sol(sodnf_pipeline_engine(a)));
    unsigned char *buf = malloc(n);
    FILE *f = fopen(ck, "rb");
    assert_int_equal(fread(buf, 1, n, f), n);
    fclose(f);
    /* version 3 is version 4 without the novelty reference: it loads, and
     * the field scores as young again */
    size_t nlen = sodnf_novelty_state_size(sodnf_pipeline_novelty(a));
    assert_true(sodnf_novelty_reads(sodnf_pipeline_novelty(a)) == 8);
    n -= 8 + nlen;
    uint32_t three = 3;
    memcpy(buf + 8, &three, 4);
    uint64_t h3 = sodnf_fnv1a(SODNF_FNV_INIT, buf, n - 8);
    memcpy(buf + n - 8, &h3, 8);
    f = fopen(v1, "wb");
    assert_int_equal(fwrite(buf, 1, n, f), n);
    fclose(f);
    sodnf_pipeline_t *b3 = make(600, 0.7);
    if (sodnf_checkpoint_load(v1, b3, 1, NULL, NULL, err, sizeof err) != 0)
        fail_msg("a version 3 checkpoint: %s", err);
    assert_int_equal(sodnf_pipeline_demo_index(b3), 8);
    assert_int_equal(sodnf_novelty_reads(sodnf_pipeline_novelty(b3)), 0);
    sodnf_pipeline_destroy(b3);
    /* version 2 is version 3 without the (empty) use part: it loads */
    size_t tail = 8 + 8 + glen; /* hash, G */
    unsigned char *v2b = malloc(n);
    memcpy(v2b, buf, n - tail - 8);
    memcpy(v2b + n - tail - 8, buf + n - tail, tail - 8);
    uint32_t two = 2;
    memcpy(v2b + 8, &two, 4);
    uint64_t h2 = sodnf_fnv1a(SODNF_FNV_INIT, v2b, n - 16);
    memcpy(v2b + n - 16, &h2, 8);
    f = fopen(v1, "wb");
    assert_int_equal(fwrite(v2b, 1, n - 8, f), n - 8);
    fclose(f);
    free(v2b);
    sodnf_pipeline_t *b2 = make(600, 0.7);
    if (sodnf_checkpoint_load(v1, b2, 1, NULL, NULL, err, sizeof err) != 0)
        fail_msg("a version 2 checkpoint: %s", err);
    assert_int_equal(sodnf_pipeline_demo_index(b2), 8);
    assert_int_equal(sodnf_places_count(sodnf_pipeline_places(b2)), sodnf_places_count(sodnf_pipeline_places(a)));
    sodnf_pipeline_destroy(b2);
    size_t m = n - 8 - 8 - glen - 8 - 8 - plen; /* hash, G, use, places */
    uint32_t one = 1;
    memcpy(buf + 8, &one, 4);
    uint64_t h = sodnf_fnv1a(SODNF_FNV_INIT, buf, m);
    memcpy(buf + m, &h, 8);
    f = fopen(v1, "wb");
    assert_int_equal(fwrite(buf, 1, m + 8, f), m + 8);
    fclose(f);
    sodnf_pipeline_t *b = make(600, 0.7);
    assert_int_equal(sodnf_checkpoint_load(v1, b, 1, NULL, NULL, err, sizeof err), 0);
    assert_int_equal(sodnf_pipeline_demo_index(b), 8);
    assert_int_equal(sodnf_places_count(sodnf_pipeline_places(b)), 0);
    static float w1[600 * 200], w2[600 * 200];
    weights(a, w1);
    weights(b, w2);
    assert_memory_equal(w1, w2, sizeof w1);
    /* a version 2 file cut short in its places part is refused */
    buf[8] = 2;
    f = fopen(v1, "wb");
    assert_int_equal(fwrite(buf, 1, m + 8, f), m + 8);
    fclose(f);
    assert_int_equal(sodnf_checkpoint_load(v1, b, 1, NULL, NULL, err, sizeof err), -1);
    free(buf);
    sodnf_pipeline_destroy(a);
    sodnf_pipeline_destroy(b);
}

static void corrupt_and_expect(const char *how, long offset, int truncate_to, const char *needle)
{
    char err[512], path[160];
    snprintf(path, sizeof path, "%s/bad.ck", dir);
    char cmd[512];
    snprintf(cmd, sizeof cmd, "cp %s %s", ck, path);
    assert_int_equal(system(cmd), 0);
    FILE *f = fopen(path, "r+b");
    if (truncate_to >= 0) {
        assert_int_equal(truncate(path, truncate_to), 0);
    } else {
        fseek(f, offset, offset < 0 ? SEEK_END : SEEK_SET);
        int c = fgetc(f);
        fseek(f, -1, SEEK_CUR);
        fputc(c ^ 0x10, f);
    }
    fclose(f);
    sodnf_pipeline_t *b = make(600, 0.7);
    static float w0[600 * 200], w1[600 * 200];
    weights(b, w0);
    assert_int_equal(sodnf_checkpoint_load(path, b, 1, NULL, NULL, err, sizeof err), -1);
    assert_int_equal(sodnf_err_kind(errno), SODNF_ERR_DAMAGED); /* the kind, as a code */
    if (!strstr(err, needle))
        fail_msg("%s: '%s' lacks '%s'", how, err, needle);
    weights(b, w1);
    assert_memory_equal(w0, w1, sizeof w0); /* untouched */
    assert_int_equal(sodnf_pipeline_demo_index(b), 0);
    sodnf_pipeline_destroy(b);
}

static void test_refuses_corrupt_files(void **state)
{
    (void)state;
    char err[512];
    sodnf_pipeline_t *a = make(600, 0.7);
    double c[64];
    feed(a, logp, 4, c);
    assert_int_equal(sodnf_checkpoint_save(ck, a, NULL, 0, err, sizeof err), 0);
    sodnf_pipeline_destroy(a);
    corrupt_and_expect("bit flip in the weights", -100, -1, "checksum");
    corrupt_and_expect("bit flip in the header", 20, -1, "checksum");
    corrupt_and_expect("truncated", 0, 5000, "checksum");
    corrupt_and_expect("tiny", 0, 10, "not a checkpoint");
    corrupt_and_expect("bad magic", 0, -1, "magic");
    /* other dimensions, other parameters, no file */
    sodnf_pipeline_t *b = make(300, 0.7);
    assert_int_equal(sodnf_checkpoint_load(ck, b, 1, NULL, NULL, err, sizeof err), -1);
    assert_int_equal(sodnf_err_kind(errno), SODNF_ERR_OTHER);
    assert_non_null(strstr(err, "n_som 600"));
    sodnf_pipeline_destroy(b);
    b = make(600, 0.5);
    assert_int_equal(sodnf_checkpoint_load(ck, b, 1, NULL, NULL, err, sizeof err), -1);
    assert_int_equal(sodnf_err_kind(errno), SODNF_ERR_OTHER);
    assert_non_null(strstr(err, "other engine or vector parameters"));
    sodnf_pipeline_destroy(b);
    /* a good checkpoint with no file descriptor left to open it: a
     * resource limit, not a bad file */
    b = make(600, 0.7);
    struct rlimit old, tight;
    assert_int_equal(getrlimit(RLIMIT_NOFILE, &old), 0);
    /* dup gives the lowest free descriptor: every one below it is taken,
     * so with it held and the limit just above it, none is free */
    int probe = dup(0);
    assert_true(probe >= 0);
    tight = old;
    tight.rlim_cur = (rlim_t)probe + 1;
    assert_int_equal(setrlimit(RLIMIT_NOFILE, &tight), 0);
    int r = sodnf_checkpoint_load(ck, b, 1, NULL, NULL, err, sizeof err);
    int e = errno;
    assert_int_equal(setrlimit(RLIMIT_NOFILE, &old), 0);
    close(probe);
    assert_int_equal(r, -1);
    assert_int_equal(sodnf_err_kind(e), SODNF_ERR_RESOURCE);
    assert_int_equal(sodnf_pipeline_demo_index(b), 0);
    char missing[160];
    snprintf(missing, sizeof missing, "%s/none.ck", dir);
    assert_int_equal(sodnf_checkpoint_load(missing, b, 1, NULL, NULL, err, sizeof err),
                     SODNF_CHECKPOINT_MISSING);
    assert_non_null(strstr(err, "none.ck"));
    sodnf_pipeline_destroy(b);
}

/* A checkpoint patched and given a correct checksum again, as a hand-made
 * or forged file would be: the values are checked, not only the bytes. */
static void forge(const char *from, const char *to, size_t off, const void *bytes, size_t n)
{
    FILE *f = fopen(from, "rb");
    assert_non_null(f);
    static unsigned char buf[8 << 20];
    size_t size = fread(buf, 1, sizeof buf, f);
    fclose(f);
    assert_true(size > off + n + 8 && size < sizeof buf);
    memcpy(buf + off, bytes, n);
    uint64_t h = sodnf_fnv1a(SODNF_FNV_INIT, buf, size - 8);
    memcpy(buf + size - 8, &h, 8);
    f = fopen(to, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(buf, 1, size, f), size);
    assert_int_equal(fclose(f), 0);
}

static void test_refuses_forged_values(void **state)
{
    (void)state;
    char err[512], path[160];
    sodnf_pipeline_t *a = make(600, 0.7);
    double c[64];
    feed(a, logp, 4, c);
    assert_int_equal(sodnf_checkpoint_save(ck, a, NULL, 0, err, sizeof err), 0);
    sodnf_pipeline_destroy(a);
    snprintf(path, sizeof path, "%s/forged.ck", dir);
    /* the layout (checkpoint.c): magic 8, version 4, n_obs 4, n_som 4,
     * params hash 8, presentations 8 at 28, demo index 8 at 36, rng 32,
     * spare 4 + 8, nv 4 at 88, the vector state, counters, extras, then
     * the weights */
    FILE *f = fopen(ck, "rb");
    unsigned char head[128];
    assert_int_equal(fread(head, 1, sizeof head, f), sizeof head);
    fclose(f);
    uint32_t nv, n_obs;
    memcpy(&nv, head + 88, 4);
    memcpy(&n_obs, head + 12, 4);
    size_t at = 92 + 8 * (size_t)nv;
    f = fopen(ck, "rb");
    uint32_t nc, nxx;
    assert_int_equal(fseek(f, (long)at, SEEK_SET), 0);
    assert_int_equal(fread(&nc, 4, 1, f), 1);
    at += 4 + 8 * (size_t)nc;
    assert_int_equal(fseek(f, (long)at, SEEK_SET), 0);
    assert_int_equal(fread(&nxx, 4, 1, f), 1);
    fclose(f);
    size_t weights = at + 4 + 8 * (size_t)nxx;
    static const struct {
        const char *how;
        size_t off;
        int kind; /* 0 int64 max, 1 float NaN, 2 float 2.0 */
        const char *says;
    } cases[] = {
        {"INT64_MAX demonstration index", 36, 0, "presentation counts out of range"},
        {"INT64_MAX presentations", 28, 0, "presentation counts out of range"},
        {"a NaN weight", 0, 1, "weight column 0 has norm nan"},
        {"a weight column of norm about 2", 0, 2, "weight column 1 has norm"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        int64_t big = INT64_MAX;
        float nan_ = NAN, two = 2.0f;
        /* kind 1: column 0's first weight; kind 2: column 1's first */
        size_t off = cases[i].kind == 0 ? cases[i].off : weights + sizeof(float) * (cases[i].kind == 2 ? n_obs : 0);
        forge(ck, path, off, cases[i].kind == 0 ? (const void *)&big : cases[i].kind == 1 ? (const void *)&nan_
                                                                                          : (const void *)&two,
              cases[i].kind == 0 ? 8 : 4);
        sodnf_pipeline_t *b = make(600, 0.7);
        int r = sodnf_checkpoint_load(path, b, 1, NULL, NULL, err, sizeof err);
        int e = errno;
        if (r != -1 || !strstr(err, cases[i].says))
            fail_msg("%s: load returned %d, said '%s' (want '%s')", cases[i].how, r, err, cases[i].says);
        assert_int_equal(sodnf_err_kind(e), SODNF_ERR_DAMAGED);
        assert_int_equal(sodnf_pipeline_demo_index(b), 0); /* untouched */
        sodnf_pipeline_destroy(b);
    }
}

static sodnf_pipeline_t *make_use(double use_anneal)
{
    sodnf_pipeline_params_t p;
    sodnf_pipeline_params_default(&p);
    p.eng.n_som = 600;
    p.eng.k_sigma_w = 26;
    p.eng.q = 0.02;
    p.eng.T_anneal = 5;
    p.eng.use_anneal = use_anneal;
    char err[256];
    sodnf_pipeline_t *pl = sodnf_pipeline_create(&p, err, sizeof err);
    if (!pl)
        fail_msg("%s", err);
    return pl;
}

/* use_anneal's per-neuron use is learnt state: saved, restored exactly
 * (the resumed run continues bit for bit), checked when loaded, and part
 * of the configuration a checkpoint belongs to. */
static void test_use_anneal_state(void **state)
{
    (void)state;
    char err[512], path[160];
    double c1[64], c2[64];
    sodnf_pipeline_t *a = make_use(3);
    assert_int_equal(feed(a, logp, 8, c1), 8);
    assert_int_equal(sodnf_checkpoint_save(ck, a, NULL, 0, err, sizeof err), 0);
    sodnf_pipeline_t *b = make_use(3);
    assert_int_equal(sodnf_checkpoint_load(ck, b, 1, NULL, NULL, err, sizeof err), 0);
    const double *ua = sodnf_use(sodnf_pipeline_engine(a)), *ub = sodnf_use(sodnf_pipeline_engine(b));
    assert_non_null(ua);
    assert_memory_equal(ua, ub, sizeof(double) * 600);
    double total = 0;
    for (int j = 0; j < 600; j++)
        total += ua[j];
    assert_true(total > 8); /* each presentation adds at least its top neuron's 1 */
    sodnf_pipeline_skip(a, 8);
    sodnf_pipeline_skip(b, 8);
    int n1 = feed(a, logp, 0, c1), n2 = feed(b, logp, 0, c2);
    assert_int_equal(n1, 10);
    assert_int_equal(n2, 10);
    assert_memory_equal(c1, c2, sizeof(double) * 10);
    /* a pipeline without the mechanism (or with another use_anneal) is
     * another configuration */
    sodnf_pipeline_t *off = make_use(0), *other = make_use(4);
    assert_int_equal(sodnf_checkpoint_load(ck, off, 1, NULL, NULL, err, sizeof err), -1);
    assert_int_equal(sodnf_err_kind(errno), SODNF_ERR_OTHER);
    assert_int_equal(sodnf_checkpoint_load(ck, other, 1, NULL, NULL, err, sizeof err), -1);
    assert_int_equal(sodnf_err_kind(errno), SODNF_ERR_OTHER);
    sodnf_pipeline_destroy(off);
    sodnf_pipeline_destroy(other);
    /* a forged use (negative, NaN) with a correct checksum: damage,
     * nothing changed. The use is the n_som doubles before G's length. */
    struct stat st;
    assert_int_equal(stat(ck, &st), 0);
    size_t glen = sodnf_sol_gram_state_size(sodnf_sol(sodnf_pipeline_engine(a)));
    size_t at = (size_t)st.st_size - 8 - glen - 8 - 8 * 600;
    double bad[2] = {-1.0, NAN};
    snprintf(path, sizeof path, "%s/forged-use.ck", dir);
    for (int k = 0; k < 2; k++) {
        forge(ck, path, at + 8 * 17, &bad[k], 8);
        sodnf_pipeline_t *c = make_use(3);
        assert_int_equal(sodnf_checkpoint_load(path, c, 1, NULL, NULL, err, sizeof err), -1);
        assert_non_null(strstr(err, "invalid neuron use"));
        assert_int_equal(sodnf_err_kind(errno), SODNF_ERR_DAMAGED);
        assert_int_equal(sodnf_pipeline_demo_index(c), 0);
        for (int j = 0; j < 600; j++)
            assert_true(sodnf_use(sodnf_pipeline_engine(c))[j] == 0);
        sodnf_pipeline_destroy(c);
    }
    sodnf_pipeline_destroy(a);
    sodnf_pipeline_destroy(b);
}

static void test_failed_save_keeps_old(void **state)
{
    (void)state;
    char err[512];
    sodnf_pipeline_t *a = make(600, 0.7);
    double c[64];
    feed(a, logp, 3, c);
    assert_int_equal(sodnf_checkpoint_save(ck, a, NULL, 0, err, sizeof err), 0);
    struct stat st0;
    stat(ck, &st0);
    /* a path in a directory that does not exist: refused, nothing replaced */
    char bad[200];
    snprintf(bad, sizeof bad, "%s/no/such/dir/x.ck", dir);
    assert_int_equal(sodnf_checkpoint_save(bad, a, NULL, 0, err, sizeof err), -1);
    assert_non_null(strstr(err, "x.ck"));
    /* the temporary file of a save is never left behind */
    char tmp[200];
    snprintf(tmp, sizeof tmp, "%s.tmp", ck);
    assert_int_equal(sodnf_checkpoint_save(ck, a, NULL, 0, err, sizeof err), 0);
    struct stat st1;
    assert_int_equal(stat(tmp, &st1), -1);
    sodnf_pipeline_t *b = make(600, 0.7);
    assert_int_equal(sodnf_checkpoint_load(ck, b, 1, NULL, NULL, err, sizeof err), 0);
    sodnf_pipeline_destroy(a);
    sodnf_pipeline_destroy(b);
}

static uint64_t hash_with(double share, double floor_)
{
    sodnf_pipeline_params_t p;
    sodnf_pipeline_params_default(&p);
    p.eng.n_som = 64;
    p.vec.path_share = share;
    p.vec.path_floor = floor_;
    char err[256];
    sodnf_pipeline_t *pl = sodnf_pipeline_create(&p, err, sizeof err);
    if (!pl)
        fail_msg("%s", err);
    uint64_t h = sodnf_checkpoint_params_hash(pl);
    sodnf_pipeline_destroy(pl);
    return h;
}

/* Where the samples lie is part of what a checkpoint was learnt from;
 * with path_share 0 the floor does not matter and the two path keys are
 * left out, as before they existed. */
/* side both: a resumed run goes on bit for bit; a checkpoint of one arm
 * is another configuration for a run of both, and the other way round,
 * said so, and the file is left as it was. */
static void test_both_arms_resume_and_refuse_one_arm(void **state)
{
    (void)state;
    char err[512];
    static float w1[600 * 300], w2[600 * 300];
    double c1[64], c2[64];
    sodnf_pipeline_t *a = make_side(600, 0.7, SODNF_ARM_BOTH);
    assert_int_equal(sodnf_pipeline_params(a)->eng.n_obs, 2 * 3 * sodnf_pipeline_params(a)->vec.M);
    int n1 = feed(a, logp, 8, c1);
    assert_int_equal(n1, 8);
    assert_int_equal(sodnf_checkpoint_save(ck, a, NULL, 0, err, sizeof err), 0);
    sodnf_pipeline_t *b = make_side(600, 0.7, SODNF_ARM_BOTH);
    assert_int_equal(sodnf_checkpoint_load(ck, b, 1, NULL, NULL, err, sizeof err), 0);
    go_on_alike(a, b, c1, c2, w1, w2, sizeof w1);
    sodnf_pipeline_destroy(b);

    struct stat before, after;
    assert_int_equal(stat(ck, &before), 0);
    sodnf_pipeline_t *r = make(600, 0.7);
    errno = 0;
    assert_int_equal(sodnf_checkpoint_load(ck, r, 1, NULL, NULL, err, sizeof err), -1);
    assert_int_equal(errno, SODNF_EOTHER);
    assert_non_null(strstr(err, "it read both arms; this run reads one"));
    assert_int_equal(stat(ck, &after), 0);
    assert_int_equal(before.st_mtime, after.st_mtime);
    assert_int_equal(before.st_size, after.st_size);
    /* the other way: a right-arm checkpoint for a run of both arms */
    feed(r, logp, 4, NULL);
    assert_int_equal(sodnf_checkpoint_save(ck, r, NULL, 0, err, sizeof err), 0);
    sodnf_pipeline_t *both = make_side(600, 0.7, SODNF_ARM_BOTH);
    errno = 0;
    assert_int_equal(sodnf_checkpoint_load(ck, both, 1, NULL, NULL, err, sizeof err), -1);
    assert_int_equal(errno, SODNF_EOTHER);
    assert_non_null(strstr(err, "it read one arm; this run reads both"));
    /* left and right give vectors of one size: the hash tells them apart */
    sodnf_pipeline_t *left = make_side(600, 0.7, SODNF_ARM_LEFT);
    errno = 0;
    assert_int_equal(sodnf_checkpoint_load(ck, left, 1, NULL, NULL, err, sizeof err), -1);
    assert_int_equal(errno, SODNF_EOTHER);
    assert_true(sodnf_checkpoint_params_hash(left) != sodnf_checkpoint_params_hash(r));
    sodnf_pipeline_destroy(left);
    sodnf_pipeline_destroy(both);
    sodnf_pipeline_destroy(r);
    sodnf_pipeline_destroy(a);
}

static void test_params_hash_and_path_keys(void **state)
{
    (void)state;
    assert_true(hash_with(0.75, 0.02) != hash_with(0, 0.02));
    assert_true(hash_with(0.75, 0.02) != hash_with(0.75, 0.03));
    assert_true(hash_with(0.5, 0.02) != hash_with(0.75, 0.02));
    assert_true(hash_with(0, 0.02) == hash_with(0, 0.5));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trip_continues_identically),
        cmocka_unit_test(test_places_resume_identically),
        cmocka_unit_test(test_saving_changes_nothing),
        cmocka_unit_test(test_version1_checkpoint_loads),
        cmocka_unit_test(test_refuses_corrupt_files),
        cmocka_unit_test(test_refuses_forged_values),
        cmocka_unit_test(test_use_anneal_state),
        cmocka_unit_test(test_failed_save_keeps_old),
        cmocka_unit_test(test_params_hash_and_path_keys),
        cmocka_unit_test(test_both_arms_resume_and_refuse_one_arm),
    };
    return cmocka_run_group_tests_name("checkpoint", tests, setup, teardown);
}
