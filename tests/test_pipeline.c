#include "testutil.h"

#include "fk.h"
#include "sodnf/pipeline.h"
#include "sodnf/rng.h"

static sodnf_pipeline_t *make(int follow, uint64_t id, int learn)
{
    sodnf_pipeline_params_t p;
    sodnf_pipeline_params_default(&p);
    p.opts.follow = follow;
    p.opts.follow_id = id;
    p.opts.learn = learn;
    p.eng.n_som = 128;
    p.eng.k_sigma_w = 26; /* a peak about 5 neurons wide on this small ring */
    char err[256];
    sodnf_pipeline_t *pl = sodnf_pipeline_create(&p, err, sizeof err);
    if (!pl)
        fail_msg("%s", err);
    return pl;
}

/* A frame of body `body` with its spine at depth z, arm angles from phase. */
static void frame(sodnf_joints_frame_t *f, int64_t utime, int64_t body, double z, double phase)
{
    m3 I = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    double o[3] = {0, 0, z};
    double th[7] = {0.3 + 0.5 * sin(phase), 0.2, 0.4 + 0.3 * cos(phase), 1.0 + 0.4 * sin(phase),
                    0.1, 0.2, 0.1};
    sodnf_arm_points_t pts;
    pose(th, SODNF_JOINT_SET_KINECT_V2, SODNF_ARM_RIGHT, I, o, &pts);
    memset(f, 0, sizeof *f);
    f->utime = utime;
    f->body_id = body;
    f->joint_set = pts.joint_set;
    f->num_joints = pts.num_joints;
    for (int j = 0; j < SODNF_JOINTS_MAX; j++) {
        f->state[j] = pts.state[j];
        for (int i = 0; i < 3; i++)
            f->position[j][i] = (float)pts.position[j][i];
    }
}

/* A tracker that loses the one person in view and finds them again under a
 * new id (MediaPipe does): with nobody else in view, the new id is the same
 * person after reid_gap of silence: the open demonstration goes on, counted
 * as a re-identification, never as another body. With a third body in
 * view, or reid_gap 0, the new id is someone else, as before. */
static int reid_run(double reid_gap, int third, sodnf_pipeline_out_t *last, sodnf_pipeline_t **plp)
{
    sodnf_pipeline_params_t p;
    sodnf_pipeline_params_default(&p);
    p.opts.learn = 0;
    p.opts.reid_gap = reid_gap;
    p.seg.mode = SODNF_SEGMENT_MARKERS;
    char err[256];
    sodnf_pipeline_t *pl = sodnf_pipeline_create(&p, err, sizeof err);
    assert_non_null(pl);
    sodnf_joints_frame_t f;
    sodnf_pipeline_out_t o;
    int64_t t = 1000000;
    sodnf_pipeline_marker(pl, t, 0, SODNF_SEGMENT_MARK_START, "wave", &o);
    for (int i = 0; i < 40; i++, t += 33333) {
        if (i >= 20 && i < 26) /* lost for 6 frames (0.2 s) */
            continue;
        frame(&f, t, i < 20 ? 1 : 2, 2.5, i * 0.1);
        sodnf_pipeline_frame(pl, &f, &o);
        if (third) { /* someone else in view the whole time */
            frame(&f, t + 1, 3, 3.5, i * 0.2);
            sodnf_pipeline_frame(pl, &f, &o);
        }
    }
    sodnf_pipeline_marker(pl, t, 0, SODNF_SEGMENT_MARK_END, "", last);
    *plp = pl;
    return last->demo ? last->demo_frames : 0;
}

/* vector_share 0.5: a demonstration's vector is made of the frames of
 * its first half only (of its duration): the same raw vector as a
 * demonstration of just those frames. */
static void test_vector_share(void **state)
{
    (void)state;
    double raw[2][512];
    int n_obs = 0;
    for (int k = 0; k < 2; k++) {
        sodnf_pipeline_params_t p;
        sodnf_pipeline_params_default(&p);
        p.opts.learn = 0;
        p.opts.vector_share = k == 0 ? 0.5 : 1;
        p.seg.mode = SODNF_SEGMENT_MARKERS;
        char err[256];
        sodnf_pipeline_t *pl = sodnf_pipeline_create(&p, err, sizeof err);
        assert_non_null(pl);
        n_obs = sodnf_pipeline_params(pl)->eng.n_obs;
        assert_true(n_obs <= 512);
        sodnf_joints_frame_t f;
        sodnf_pipeline_out_t o;
        int64_t t = 1000000;
        int frames = k == 0 ? 41 : 21; /* 40 intervals, half of them: 20 */
        sodnf_pipeline_marker(pl, t, 0, SODNF_SEGMENT_MARK_START, "x", &o);
        for (int i = 0; i < frames; i++, t += 33333) {
            frame(&f, t, 1, 2.5, i * 0.05);
            sodnf_pipeline_frame(pl, &f, &o);
        }
        sodnf_pipeline_marker(pl, t - 33333, 0, SODNF_SEGMENT_MARK_END, "", &o);
        assert_true(o.demo);
        assert_int_equal(o.vector_reject, SODNF_VECTOR_OK);
        memcpy(raw[k], o.raw, sizeof(double) * (size_t)n_obs);
        sodnf_pipeline_destroy(pl);
    }
    for (int i = 0; i < n_obs; i++)
        assert_float_equal(raw[0][i], raw[1][i], 1e-9);
}

static void test_reidentification(void **state)
{
    (void)state;
    sodnf_pipeline_out_t o;
    sodnf_pipeline_t *pl;
    /* the same person: 20 + 14 frames in one demonstration */
    assert_int_equal(reid_run(0.1, 0, &o, &pl), 34);
    assert_int_equal(sodnf_pipeline_count(pl, SODNF_PIPE_REIDENTIFIED), 1);
    assert_int_equal(sodnf_pipeline_count(pl, SODNF_PIPE_OTHER_BODY), 0);
    assert_int_equal(sodnf_segment_count(sodnf_pipeline_segment(pl), SODNF_SEGMENT_BODY_LOST), 0);
    assert_int_equal(o.demo_body, 1); /* the person's first id */
    sodnf_pipeline_destroy(pl);
    /* someone else in view: body 2 is not the followed person; the
     * demonstration holds body 1's 20 frames */
    assert_int_equal(reid_run(0.1, 1, &o, &pl), 20);
    assert_int_equal(sodnf_pipeline_count(pl, SODNF_PIPE_REIDENTIFIED), 0);
    assert_int_equal(sodnf_pipeline_count(pl, SODNF_PIPE_OTHER_BODY), 34 + 14);
    sodnf_pipeline_destroy(pl);
    /* reid_gap 0: off, as before (body 2 waits out body_timeout) */
    assert_int_equal(reid_run(0, 0, &o, &pl), 20);
    assert_int_equal(sodnf_pipeline_count(pl, SODNF_PIPE_REIDENTIFIED), 0);
    assert_int_equal(sodnf_pipeline_count(pl, SODNF_PIPE_OTHER_BODY), 14);
    sodnf_pipeline_destroy(pl);
}

static void test_follow_first(void **state)
{
    (void)state;
    sodnf_pipeline_t *pl = make(SODNF_FOLLOW_FIRST, 0, 0);
    sodnf_joints_frame_t f;
    sodnf_pipeline_out_t o;
    int64_t t = 0;
    for (int i = 0; i < 10; i++, t += 33333) {
        frame(&f, t, 1, 2.5, i * 0.1);
        sodnf_pipeline_frame(pl, &f, &o);
        assert_true(o.followed && o.accepted);
        frame(&f, t + 1, 2, 1.5, i * 0.1);
        sodnf_pipeline_frame(pl, &f, &o);
        assert_false(o.followed);
    }
    assert_int_equal(sodnf_pipeline_count(pl, SODNF_PIPE_OTHER_BODY), 10);
    /* body 1 leaves: after body_timeout (2 s) body 2 is followed */
    t += 1000000;
    frame(&f, t, 2, 1.5, 0);
    sodnf_pipeline_frame(pl, &f, &o);
    assert_false(o.followed);
    t += 1500000;
    frame(&f, t, 2, 1.5, 0);
    sodnf_pipeline_frame(pl, &f, &o);
    assert_true(o.followed);
    sodnf_pipeline_destroy(pl);
}

/* A real sequence of a lab: the followed person demonstrates, someone else
 * walks past with frames whose timestamps are slightly older (another
 * tracker, another clock), a duplicate frame of the followed person, and
 * markers from the other person's body: nothing of it takes the follow or
 * cuts the demonstration. */
static void test_passers_by_change_nothing(void **state)
{
    (void)state;
    sodnf_pipeline_t *pl = make(SODNF_FOLLOW_FIRST, 0, 0);
    sodnf_joints_frame_t f;
    sodnf_pipeline_out_t o;
    int64_t t = 1000000;
    int demos = 0;
    for (int d = 0; d < 3; d++) {
        sodnf_pipeline_marker(pl, t, 1, SODNF_SEGMENT_MARK_START, "mine", &o);
        for (int i = 0; i < 30; i++, t += 33333) {
            frame(&f, t, 1, 2.5, 0.1 * i + d);
            sodnf_pipeline_frame(pl, &f, &o);
            assert_true(o.followed);
            /* the same frame again (a duplicate) */
            sodnf_pipeline_frame(pl, &f, &o);
            assert_true(o.followed);
            /* a passer-by, a little in the past */
            frame(&f, t - 20000, 7, 1.2, 0.3 * i);
            sodnf_pipeline_frame(pl, &f, &o);
            assert_false(o.followed);
            if (i == 15) {
                /* their END and START: for their body, not ours */
                sodnf_pipeline_marker(pl, t, 7, SODNF_SEGMENT_MARK_END, "", &o);
                assert_false(o.demo);
                sodnf_pipeline_marker(pl, t, 7, SODNF_SEGMENT_MARK_START, "theirs", &o);
            }
        }
        sodnf_pipeline_marker(pl, t, 1, SODNF_SEGMENT_MARK_END, "", &o);
        assert_true(o.demo);
        assert_string_equal(o.label, "mine");
        demos++;
        t += 1000000;
    }
    assert_int_equal(demos, 3);
    assert_int_equal(sodnf_pipeline_count(pl, SODNF_PIPE_MARKERS_OTHER_BODY), 6);
    /* a marker for "the followed body" (0) is ours */
    sodnf_pipeline_marker(pl, t, 0, SODNF_SEGMENT_MARK_START, "any", &o);
    for (int i = 0; i < 30; i++, t += 33333) {
        frame(&f, t, 1, 2.5, 0.1 * i);
        sodnf_pipeline_frame(pl, &f, &o);
    }
    sodnf_pipeline_marker(pl, t, 0, SODNF_SEGMENT_MARK_END, "", &o);
    assert_true(o.demo);
    assert_string_equal(o.label, "any");
    sodnf_pipeline_destroy(pl);
}

static void test_follow_id_and_nearest(void **state)
{
    (void)state;
    sodnf_pipeline_t *pl = make(SODNF_FOLLOW_ID, 5, 0);
    sodnf_joints_frame_t f;
    sodnf_pipeline_out_t o;
    frame(&f, 0, 4, 2, 0);
    sodnf_pipeline_frame(pl, &f, &o);
    assert_false(o.followed);
    frame(&f, 10, 5, 2, 0);
    sodnf_pipeline_frame(pl, &f, &o);
    assert_true(o.followed);
    sodnf_pipeline_destroy(pl);

    /* nearest: the followed body keeps the follow while it is there, however
     * near the others come; once it is gone, the nearest of the bodies
     * seen lately takes over */
    pl = make(SODNF_FOLLOW_NEAREST, 0, 0);
    int64_t t = 0;
    for (int i = 0; i < 10; i++, t += 33333) {
        frame(&f, t, 1, 3.0, 0.1 * i);
        sodnf_pipeline_frame(pl, &f, &o);
        assert_true(o.followed);
        frame(&f, t + 1, 2, 2.0, 0); /* nearer: still not followed */
        sodnf_pipeline_frame(pl, &f, &o);
        assert_false(o.followed);
        frame(&f, t + 2, 3, 1.5, 0); /* nearer still */
        sodnf_pipeline_frame(pl, &f, &o);
        assert_false(o.followed);
    }
    /* body 1 leaves; bodies 2 and 3 go on. Once body 1 has been gone for
     * body_timeout (2 s), body 2's frame comes first each time, but 3 is
     * nearer: 3 takes over, 2 never does */
    int64_t left = t, taken = -1;
    for (; t < left + 3000000; t += 33333) {
        frame(&f, t, 2, 2.0, 0);
        sodnf_pipeline_frame(pl, &f, &o);
        assert_false(o.followed);
        frame(&f, t + 1, 3, 1.5, 0);
        sodnf_pipeline_frame(pl, &f, &o);
        if (o.followed && taken < 0)
            taken = t;
        if (taken < 0)
            assert_true(t - left <= 2000000 + 33333);
    }
    assert_true(taken > 0);
    frame(&f, t + 2, 2, 2.0, 0);
    sodnf_pipeline_frame(pl, &f, &o);
    assert_false(o.followed);
    sodnf_pipeline_destroy(pl);
}

static int run_demo(sodnf_pipeline_t *pl, int64_t *t, const char *label, double speed, sodnf_pipeline_out_t *last)
{
    sodnf_joints_frame_t f;
    sodnf_pipeline_out_t o;
    sodnf_pipeline_marker(pl, *t, 0, SODNF_SEGMENT_MARK_START, label, &o);
    for (int i = 0; i < 30; i++, *t += 33333) {
        frame(&f, *t, 1, 2.5, i * speed);
        sodnf_pipeline_frame(pl, &f, &o);
        assert_false(o.demo);
    }
    sodnf_pipeline_marker(pl, *t, 0, SODNF_SEGMENT_MARK_END, "", last);
    *t += 1000000;
    return last->demo;
}

static void test_demos_reach_the_engine(void **state)
{
    (void)state;
    sodnf_pipeline_t *pl = make(SODNF_FOLLOW_FIRST, 0, 1);
    int64_t t = 0;
    sodnf_pipeline_out_t o;
    assert_true(run_demo(pl, &t, "first", 0.1, &o));
    assert_true(o.presented);
    assert_int_equal(o.demo_index, 0);
    assert_string_equal(o.label, "first");
    assert_int_equal(o.vector_reject, SODNF_VECTOR_OK);
    assert_non_null(o.vector);
    /* the very first vector is centred to zero: no drive, no peak */
    assert_int_equal(o.centroid.region_length, 0);
    assert_true(run_demo(pl, &t, "second", 0.2, &o));
    assert_int_equal(o.demo_index, 1);
    assert_true(o.centroid.valid);
    assert_string_equal(o.label, "second");
    assert_int_equal(sodnf_pipeline_count(pl, SODNF_PIPE_PRESENTATIONS), 2);
    assert_int_equal(sodnf_presentations(sodnf_pipeline_engine(pl)), 2);
    /* a bad marker event is counted and changes nothing */
    assert_int_equal(sodnf_pipeline_marker(pl, t, 0, 9, "", &o), -1);
    assert_int_equal(sodnf_pipeline_count(pl, SODNF_PIPE_BAD_MARKERS), 1);
    /* skipping: the next demonstration is not presented and not numbered */
    sodnf_pipeline_skip(pl, 1);
    assert_true(run_demo(pl, &t, "skipped", 0.15, &o));
    assert_false(o.presented);
    assert_true(run_demo(pl, &t, "third", 0.15, &o));
    assert_true(o.presented);
    assert_int_equal(o.demo_index, 2);
    assert_int_equal(sodnf_presentations(sodnf_pipeline_engine(pl)), 3);
    sodnf_pipeline_destroy(pl);
}

/* A raw vector entered at the vector step gives what the same
 * demonstration cut from frames gives: same vector, same centroid. */
static void test_raw_entry_equals_frames(void **state)
{
    (void)state;
    sodnf_pipeline_t *a = make(SODNF_FOLLOW_FIRST, 0, 1), *b = make(SODNF_FOLLOW_FIRST, 0, 1);
    int n = sodnf_pipeline_params(a)->eng.n_obs;
    double *raw = malloc(sizeof(double) * (size_t)n);
    float *q = malloc(sizeof(float) * (size_t)n);
    int64_t t = 0;
    for (int d = 0; d < 4; d++) {
        sodnf_pipeline_out_t oa, ob;
        assert_true(run_demo(a, &t, "x", 0.1 + 0.05 * d, &oa));
        assert_true(oa.presented);
        memcpy(raw, oa.raw, sizeof(double) * (size_t)n);
        memcpy(q, oa.vector, sizeof(float) * (size_t)n);
        assert_int_equal(sodnf_pipeline_raw(b, raw, "x", oa.demo_utime, &ob), 0);
        assert_true(ob.presented);
        assert_int_equal(ob.demo_index, oa.demo_index);
        assert_string_equal(ob.label, "x");
        assert_memory_equal(ob.vector, q, sizeof(float) * (size_t)n);
        assert_int_equal(ob.centroid.valid, oa.centroid.valid);
        assert_close(ob.centroid.centre, oa.centroid.centre, 0);
        assert_close(ob.centroid.peak, oa.centroid.peak, 0);
    }
    /* a NaN is refused, counted, and changes nothing */
    raw[3] = NAN;
    sodnf_pipeline_out_t o;
    assert_int_equal(sodnf_pipeline_raw(b, raw, "bad", 0, &o), -1);
    assert_false(o.presented);
    assert_int_equal(sodnf_pipeline_count(b, SODNF_PIPE_VECTOR_REJECTED), 1);
    assert_int_equal(sodnf_pipeline_count(b, SODNF_PIPE_PRESENTATIONS), 4);
    free(raw);
    free(q);
    sodnf_pipeline_destroy(a);
    sodnf_pipeline_destroy(b);
}

/* The novel flag on hand-built clusters of raw vectors: a young field
 * calls everything new and gives no score; once two clusters are learnt a
 * third one's first presentation is novel (a score above the threshold)
 * and a known cluster's is not; with novelty_restart the novel one turns
 * back its neurons' clocks, and a refused key pair is said at create. */
static void test_novel_flag_and_restart(void **state)
{
    (void)state;
    for (int restart = 0; restart < 2; restart++) {
        sodnf_pipeline_params_t p;
        sodnf_pipeline_params_default(&p);
        p.eng.n_som = 256;
        p.eng.k_sigma_w = 26;
        if (restart) {
            p.eng.use_anneal = 30;
            p.novelty.restart = 1;
        }
        char err[256];
        sodnf_pipeline_t *pl = sodnf_pipeline_create(&p, err, sizeof err);
        if (!pl)
            fail_msg("%s", err);
        int n = sodnf_pipeline_params(pl)->eng.n_obs;
        double *raw = malloc(sizeof(double) * (size_t)n), *proto = malloc(sizeof(double) * 3 * (size_t)n);
        assert_non_null(raw);
        assert_non_null(proto);
        sodnf_rng_t r;
        sodnf_rng_seed(&r, 3);
        for (int i = 0; i < 3 * n; i++)
            proto[i] = sodnf_rng_normal(&r);
        sodnf_pipeline_out_t o;
        int64_t t = 0;
        for (int k = 0; k < 80; k++) {
            for (int i = 0; i < n; i++)
                raw[i] = proto[(k % 2) * n + i] + 0.1 * sodnf_rng_normal(&r);
            assert_int_equal(sodnf_pipeline_raw(pl, raw, k % 2 ? "b" : "a", t += 1000, &o), 0);
            assert_true(o.presented);
            if (k < p.novelty.min_reads) {
                assert_true(isnan(o.novelty_score));
                assert_int_equal(o.novel, 1);
            }
        }
        assert_int_equal(sodnf_novelty_reads(sodnf_pipeline_novelty(pl)), 80 < p.novelty.window ? 80 : p.novelty.window);
        for (int i = 0; i < n; i++)
            raw[i] = proto[i] + 0.1 * sodnf_rng_normal(&r);
        assert_int_equal(sodnf_pipeline_raw(pl, raw, "a", t += 1000, &o), 0);
        print_message("known: score %.2f (raw %.3f)\n", o.novelty_score, o.novelty);
        assert_true(isfinite(o.novelty_score));
        assert_int_equal(o.novel, 0);
        assert_int_equal(o.restarted, 0);
        for (int i = 0; i < n; i++)
            raw[i] = proto[2 * n + i] + 0.1 * sodnf_rng_normal(&r);
        assert_int_equal(sodnf_pipeline_raw(pl, raw, "c", t += 1000, &o), 0);
        print_message("new: score %.2f (raw %.3f)\n", o.novelty_score, o.novelty);
        assert_true(o.novelty_score > p.novelty.threshold);
        assert_int_equal(o.novel, 1);
        assert_int_equal(o.restarted, restart);
        free(raw);
        free(proto);
        sodnf_pipeline_destroy(pl);
    }
    sodnf_pipeline_params_t p;
    sodnf_pipeline_params_default(&p);
    p.novelty.restart = 0.5; /* without use_anneal there is no clock to turn back */
    char err[256] = "";
    assert_null(sodnf_pipeline_create(&p, err, sizeof err));
    assert_non_null(strstr(err, "novelty_restart"));
}

static void test_config_keys_unique(void **state)
{
    (void)state;
    sodnf_pipeline_params_t p;
    sodnf_pipeline_params_default(&p);
    sodnf_config_group_t g[SODNF_PIPELINE_GROUPS];
    sodnf_pipeline_config_groups(&p, g);
    for (int a = 0; a < SODNF_PIPELINE_GROUPS; a++)
        for (size_t i = 0; i < g[a].nkeys; i++)
            for (int b = a; b < SODNF_PIPELINE_GROUPS; b++)
                for (size_t j = (a == b ? i + 1 : 0); j < g[b].nkeys; j++)
                    if (strcmp(g[a].keys[i].name, g[b].keys[j].name) == 0)
                        fail_msg("key %s appears twice", g[a].keys[i].name);
    /* and a bad value in any module is refused at create, naming the key */
    char err[256] = "";
    p.seg.speed_on = 0;
    assert_null(sodnf_pipeline_create(&p, err, sizeof err));
    assert_non_null(strstr(err, "speed_off"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_follow_first),
        cmocka_unit_test(test_reidentification),
        cmocka_unit_test(test_vector_share),
        cmocka_unit_test(test_follow_id_and_nearest),
        cmocka_unit_test(test_passers_by_change_nothing),
        cmocka_unit_test(test_demos_reach_the_engine),
        cmocka_unit_test(test_raw_entry_equals_frames),
        cmocka_unit_test(test_novel_flag_and_restart),
        cmocka_unit_test(test_config_keys_unique),
    };
    return cmocka_run_group_tests_name("pipeline", tests, NULL, NULL);
}
