/*
 * sodnf-sim: simulated reach-to-grasp demonstrations (docs/model.md §8, thesis 4.3).
 *
 * For each scenario (a-j of the thesis's Figure 4.2) and each joint expense
 * combination lambda in {1, 10, 100}^7, the planner gives the direct
 * movement, or where it collides with the obstacle up to 10 bounce
 * movements (src/sim.c). This tool draws movements from that set, plays
 * them as Kinect v2 skeletons of an adult facing the camera at `--rate` Hz
 * with tracker noise, dropped frames and inferred joints, and writes an LCM
 * log with START/END markers labelled by scenario.
 *
 *   sodnf-sim --out sim.lcmlog [--count N | --all] [--scenarios a,b,...]
 *             [--seed S] [--noise M] [--drop P] [--inferred P]
 *             [--trajectories T.csv] [--maps DIR]
 */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "sodnf/lcm/log.h"
#include "sodnf/lcm/msg.h"
#include "sodnf/outfile.h"
#include "sodnf/rng.h"
#include "sodnf/segment.h"
#include "sodnf/offline/sim.h"

typedef struct {
    int count, all;
    uint64_t seed;
    double noise, drop, inferred, rate, rest;
    char scenarios[64];
    char stages[128];
    int bystanders;
} opts_t;

static const sodnf_config_key_t keys[] = {
    {"count", SODNF_CONFIG_INT, offsetof(opts_t, count), 1, 1 << 24, "", "movements per scenario, drawn at random from its set", NULL},
    {"all", SODNF_CONFIG_BOOL, offsetof(opts_t, all), 0, 1, "", "every movement of every lambda (the thesis-sized set)", NULL},
    {"seed", SODNF_CONFIG_U64, offsetof(opts_t, seed), 0, 0, "", "seed of the draw, the order and the noise", NULL},
    {"noise", SODNF_CONFIG_DOUBLE, offsetof(opts_t, noise), 0, 1, "m", "tracker noise: sd of every joint coordinate", NULL},
    {"drop", SODNF_CONFIG_DOUBLE, offsetof(opts_t, drop), 0, 0.9, "", "probability that a frame is lost", NULL},
    {"inferred", SODNF_CONFIG_DOUBLE, offsetof(opts_t, inferred), 0, 1, "", "probability that an arm joint is only inferred (3x noise)", NULL},
    {"rate", SODNF_CONFIG_DOUBLE, offsetof(opts_t, rate), 1, 1000, "Hz", "tracker frame rate", NULL},
    {"rest", SODNF_CONFIG_DOUBLE, offsetof(opts_t, rest), 0, 60, "s", "resting frames between movements", NULL},
    {"scenarios", SODNF_CONFIG_STRING, offsetof(opts_t, scenarios), 0, 0, "", "comma-separated scenario labels (default: empty, every one of a-j)", NULL},
    {"stages", SODNF_CONFIG_STRING, offsetof(opts_t, stages), 0, 0, "",
     "class-incremental stream, e.g. 1-5:2,1-10:2: each stage a range of the scenarios used (1-based, in label "
     "order) and its passes over their movements, each pass shuffled (default: empty, every movement once)", NULL},
    {"bystanders", SODNF_CONFIG_INT, offsetof(opts_t, bystanders), 0, 15, "",
     "other people in view (body ids 2, 3, ...), each 0.8 m further along x and making the same movement: what "
     "the daemon's follow policy must ignore, and a load (a crowd's frames)", NULL},
};

typedef struct {
    int scenario;
    sodnf_sim_move_t move;
} item_t;

static int write_maps(const char *dir)
{
    if (mkdir(dir, 0755) != 0 && errno != EEXIST)
        return -1;
    /* name: "a: SC at CP1" (the label kept in front, so a picture's legend
     * still matches the tables), for --names */
    const char *names[5] = {"position", "object", "obstacle", "target", "name"};
    for (int m = 0; m < 5; m++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/scenario_%s.csv", dir, names[m]);
        char err[SODNF_PATH_MAX + 256];
        sodnf_outfile_t of;
        FILE *f = sodnf_outfile_open(&of, path, NULL, 0, err, sizeof err);
        if (!f) {
            cli_eprintf("sodnf-sim: %s\n", err);
            return -1;
        }
        fprintf(f, "# scenario -> %s (sodnf-sim)\n", names[m]);
        for (int i = 0; i < sodnf_sim_scenario_count(); i++) {
            const sodnf_sim_scenario_t *s = sodnf_sim_scenario(i);
            if (m == 0)
                fprintf(f, "%s,%s\n", s->label, s->position);
            else if (m == 1)
                fprintf(f, "%s,%s\n", s->label, s->object);
            else if (m == 2)
                fprintf(f, "%s,%s\n", s->label, s->obstacle);
            else if (m == 3)
                fprintf(f, "%s,%s at %s\n", s->label, s->object, s->position);
            else
                fprintf(f, "%s,%s: %s\n", s->label, s->label, s->name);
        }
        if (sodnf_outfile_commit(&of, err, sizeof err) < 0) {
            cli_eprintf("sodnf-sim: %s\n", err);
            return -1;
        }
    }
    return 0;
}

int main(int argc, char **argv)
{
    opts_t o = {20, 0, 1, 0.005, 0.01, 0.02, 30, 0.3, "", "", 0};
    sodnf_config_group_t g = {keys, sizeof keys / sizeof keys[0], &o};
    const char *out = NULL, *traj = NULL, *maps = NULL;
    char usage[4096];
    int u = snprintf(usage, sizeof usage,
                     "usage: sodnf-sim --out LOG [--trajectories T.csv] [--maps DIR] [options]\n"
                     "  --out LOG             the skeleton and marker log to write\n"
                     "  --trajectories T.csv  also every movement's joint angles over time\n"
                     "  --maps DIR            also label maps from scenario to position, object, ...\n"
                     "scenarios:\n");
    for (int k = 0; k < sodnf_sim_scenario_count() && u > 0 && (size_t)u < sizeof usage; k++)
        u += snprintf(usage + u, sizeof usage - (size_t)u, "  %s  %s\n", sodnf_sim_scenario(k)->label,
                      sodnf_sim_scenario(k)->name);
    cli_spec_t spec = {"sodnf-sim", usage, "simulation parameters", &g, 1, NULL};
    cli_t cl;
    if (cli_begin(&cl, &spec, argc, argv) != 0)
        return cli_exit(&cl);
    while (cli_more(&cl))
        if (!(cli_opt(&cl, "out", &out) || cli_opt(&cl, "trajectories", &traj) ||
              cli_opt(&cl, "maps", &maps)))
            cli_param(&cl);
    if (cli_end(&cl) != 0)
        return cli_exit(&cl);
    cli_free(&cl);
    if (!out) {
        cli_eprintf("sodnf-sim: --out LOG is required (see --help)\n");
        return 2;
    }
    int use[10] = {0}, nuse = 0;
    if (o.scenarios[0]) {
        char buf[64];
        snprintf(buf, sizeof buf, "%s", o.scenarios);
        for (char *t = strtok(buf, ","); t; t = strtok(NULL, ",")) {
            int k = sodnf_sim_scenario_find(t);
            if (k < 0) {
                cli_eprintf("sodnf-sim: scenarios: '%s' is not one of a-j\n", t);
                return 2;
            }
            use[k] = 1;
        }
    } else
        for (int k = 0; k < 10; k++)
            use[k] = 1;
    int rank[10]; /* a scenario's class in a stage plan: 1.. in label order */
    for (int k = 0; k < 10; k++) {
        nuse += use[k];
        rank[k] = use[k] ? nuse : 0;
    }
    cli_stage_t stage[CLI_MAX_STAGES];
    int nstage = 0;
    if (o.stages[0]) {
        char perr[256];
        if ((nstage = cli_stages_parse(o.stages, stage, perr, sizeof perr)) < 0) {
            cli_eprintf("sodnf-sim: stages: %s\n", perr);
            return 2;
        }
        for (int q = 0; q < nstage; q++)
            if (stage[q].hi > nuse) {
                cli_eprintf("sodnf-sim: stages: stage %d names class %d, but %d scenarios are used\n", q + 1,
                            stage[q].hi, nuse);
                return 2;
            }
    }
    if (maps && write_maps(maps) < 0) {
        cli_eprintf("sodnf-sim: cannot write the maps in %s: %s\n", maps, strerror(errno));
        return 1;
    }

    sodnf_sim_arm_t arm;
    sodnf_sim_arm_default(&arm);
    sodnf_rng_t r;
    sodnf_rng_seed(&r, o.seed);
    /* plan */
    size_t cap = 1024, n = 0;
    item_t *items = cli_xrealloc("sodnf-sim", NULL, (size_t)cap, sizeof(item_t));
    int per_scen[10] = {0}, infeasible[10] = {0};
    cli_progress_t prog;
    cli_progress_init(&prog, "sodnf-sim planning");
    double t0 = cli_now();
    sodnf_sim_move_t moves[10];
    for (int k = 0; k < 10; k++) {
        if (!use[k])
            continue;
        const sodnf_sim_scenario_t *sc = sodnf_sim_scenario(k);
        int draws = o.all ? SODNF_SIM_LAMBDA_COMBOS : o.count, got = 0, tries = 0;
        for (int d = 0; got < draws && tries < 50 * draws + 100; d++, tries++) {
            int li = o.all ? d : (int)sodnf_rng_below(&r, SODNF_SIM_LAMBDA_COMBOS);
            if (o.all && d >= SODNF_SIM_LAMBDA_COMBOS)
                break;
            double lam[7];
            sodnf_sim_lambda(li, lam);
            int m = sodnf_sim_plan(&arm, sc, lam, 10, moves);
            if (m == 0) {
                infeasible[k]++;
                continue;
            }
            int from = 0, to = m;
            if (!o.all) { /* one of the lambda's movements */
                from = (int)sodnf_rng_below(&r, (uint64_t)m);
                to = from + 1;
            }
            for (int j = from; j < to; j++) {
                if (n == cap) {
                    item_t *ni = realloc(items, sizeof(item_t) * (cap *= 2));
                    if (!ni) {
                        cli_eprintf("sodnf-sim: out of memory\n");
                        return 1;
                    }
                    items = ni;
                }
                items[n].scenario = k;
                items[n].move = moves[j];
                n++;
                per_scen[k]++;
            }
            got++;
            cli_progress_update(&prog, (double)(k * draws + got), (double)nuse * draws, "lambda combinations");
        }
    }
    cli_progress_end(&prog);
    double t_plan = cli_now() - t0;
    /* presentation order: shuffled */
    for (size_t i = n; i > 1; i--) {
        size_t j = sodnf_rng_below(&r, i);
        item_t t = items[i - 1];
        items[i - 1] = items[j];
        items[j] = t;
    }
    /* the stream: every movement once, or the stages' passes, each pass
     * over its classes' movements in an order of its own */
    uint64_t ns64 = nstage ? 0 : n;
    for (int q = 0; q < nstage; q++) {
        uint64_t per = 0;
        for (size_t i = 0; i < n; i++)
            per += rank[items[i].scenario] >= stage[q].lo && rank[items[i].scenario] <= stage[q].hi;
        ns64 += per * (uint64_t)stage[q].passes;
    }
    /* a plan's passes multiply the movements: refuse a stream no log
     * would hold rather than overflow a count */
    if (ns64 > 100000000) {
        cli_eprintf("sodnf-sim: stages: %" PRIu64 " movements in the stream (at most 100000000)\n", ns64);
        free(items);
        return 2;
    }
    size_t ns = (size_t)ns64;
    size_t *order = cli_xrealloc("sodnf-sim", NULL, ns ? ns : 1, sizeof(size_t)), no = 0;
    if (!nstage)
        for (size_t i = 0; i < n; i++)
            order[no++] = i;
    for (int q = 0; q < nstage; q++)
        for (int pass = 0; pass < stage[q].passes; pass++) {
            size_t from = no;
            for (size_t i = 0; i < n; i++)
                if (rank[items[i].scenario] >= stage[q].lo && rank[items[i].scenario] <= stage[q].hi)
                    order[no++] = i;
            for (size_t i = no - from; i > 1; i--) {
                size_t j = sodnf_rng_below(&r, i), t = order[from + i - 1];
                order[from + i - 1] = order[from + j];
                order[from + j] = t;
            }
        }
    char err[SODNF_PATH_MAX + 256];
    sodnf_outfile_t to;
    memset(&to, 0, sizeof to);
    {
        /* the same file under two names (./x, a link) too */
        sodnf_path_use_t use[2 + CLI_MAX_READ] = {{"--out", out, 1}, {"--trajectories", traj, 1}};
        int nu = cli_inputs_add(&cl, use, 2, 2 + CLI_MAX_READ); /* its --config files */
        char perr[2 * SODNF_PATH_MAX + 256];
        if (sodnf_paths_distinct(use, nu, perr, sizeof perr) < 0) {
            cli_eprintf("sodnf-sim: %s\n", perr);
            free(items);
            free(order);
            return 2;
        }
    }
    sodnf_log_writer_t lw;
    if (sodnf_log_writer_begin(&lw, out, NULL, 0, err, sizeof err) < 0) {
        cli_eprintf("sodnf-sim: %s\n", err);
        free(items);
        free(order);
        return 1;
    }
    lcm_eventlog_t *log = lw.log;
    FILE *tf = traj ? sodnf_outfile_open(&to, traj, NULL, 0, err, sizeof err) : NULL;
    if (traj && !tf) {
        cli_eprintf("sodnf-sim: %s\n", err);
        sodnf_log_writer_abort(&lw);
        free(items);
        free(order);
        return 1;
    }
    int wbad = 0;
    if (tf)
        fprintf(tf, "# sodnf-sim seed %" PRIu64 "\nmovement,scenario,frame,utime,alpha,beta,gamma,eps,rho,phi,psi\n",
                o.seed);
    /* the planner's body, placed where sodnf_kin_body_default puts a person in
     * front of the camera */
    sodnf_kin_body_t body = arm.body, placed;
    sodnf_kin_body_default(&placed);
    memcpy(body.R, placed.R, sizeof body.R);
    memcpy(body.origin, placed.origin, sizeof body.origin);
    const sodnf_joints_arm_t *J = &sodnf_joints_get(SODNF_JOINT_SET_KINECT_V2)->arm[SODNF_ARM_RIGHT];
    int arm_joints[6] = {J->shoulder, J->elbow, J->wrist, J->hand, J->hand_tip, J->thumb};
    int64_t t = 1000000, dt = (int64_t)llround(1e6 / o.rate);
    uint64_t frames = 0, dropped = 0;
    unsigned char buf[1024];
    cli_progress_init(&prog, "sodnf-sim writing");
    for (size_t oi = 0; oi < no; oi++) {
        const item_t *it = &items[order[oi]];
        const sodnf_sim_move_t *m = &it->move;
        int nf = (int)lround(m->duration * (1 + 0.1 * (2 * sodnf_rng_uniform(&r) - 1)) * o.rate) + 1;
        int nrest = (int)lround(o.rest * o.rate);
        const char *label = sodnf_sim_scenario(it->scenario)->label;
        for (int f = -nrest; f < nf; f++, t += dt) {
            if (f == 0) {
                int len = sodnf_msg_encode_marker(t, 1, SODNF_SEGMENT_MARK_START, label, buf, sizeof buf);
                wbad |= len < 0 || sodnf_msg_log_write(log, SODNF_MSG_CH_MARKER, t, buf, len) < 0;
            }
            double th[7];
            sodnf_sim_theta_at(&arm, m, f < 0 ? 0 : (double)f / (nf - 1), th);
            if (tf && f >= 0)
                fprintf(tf, "%zu,%s,%d,%" PRId64 ",%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", oi, label, f, t,
                        th[0], th[1], th[2], th[3], th[4], th[5], th[6]);
            if (o.drop > 0 && sodnf_rng_uniform(&r) < o.drop && f > 0 && f < nf - 1) {
                dropped++;
                continue;
            }
            sodnf_arm_points_t p;
            sodnf_kin_pose(&body, th, SODNF_JOINT_SET_KINECT_V2, SODNF_ARM_RIGHT, &p);
            for (int j = 0; j < 25; j++) {
                int inf = 0;
                for (int q = 0; q < 6; q++)
                    if (arm_joints[q] == j && o.inferred > 0 && sodnf_rng_uniform(&r) < o.inferred)
                        inf = 1;
                if (inf)
                    p.state[j] = SODNF_JOINT_INFERRED;
                double sd = o.noise * (inf ? 3 : 1);
                if (sd > 0)
                    for (int c = 0; c < 3; c++)
                        p.position[j][c] += sd * sodnf_rng_normal(&r);
            }
            sodnf_joints_frame_t fr;
            sodnf_kin_to_frame(&p, t, 1, &fr);
            int len = sodnf_msg_encode_frame(&fr, buf, sizeof buf);
            /* the person demonstrating first (follow = first follows them),
             * then the bystanders at the same frame time */
            wbad |= len < 0 || sodnf_msg_log_write(log, SODNF_MSG_CH_SKELETON, t, buf, len) < 0;
            for (int b = 1; b <= o.bystanders && !wbad; b++) {
                sodnf_joints_frame_t fb = fr;
                fb.body_id = 1 + b;
                for (int j = 0; j < fb.num_joints; j++)
                    fb.position[j][0] += (float)(0.8 * b);
                int bl = sodnf_msg_encode_frame(&fb, buf, sizeof buf);
                wbad |= bl < 0 || sodnf_msg_log_write(log, SODNF_MSG_CH_SKELETON, t, buf, bl) < 0;
            }
            if (wbad) {
                cli_eprintf("sodnf-sim: writing %s failed: %s (nothing written there)\n", out,
                        strerror(errno ? errno : EIO));
                sodnf_log_writer_abort(&lw);
                sodnf_outfile_abort(&to);
                free(items);
                free(order);
                return 1;
            }
            frames++;
            if (f == nf - 1) {
                int ml = sodnf_msg_encode_marker(t, 1, SODNF_SEGMENT_MARK_END, "", buf, sizeof buf);
                wbad |= ml < 0 || sodnf_msg_log_write(log, SODNF_MSG_CH_MARKER, t, buf, ml) < 0;
            }
        }
        if ((oi & 255) == 0)
            cli_progress_update(&prog, (double)oi, (double)no, "movements");
    }
    cli_progress_end(&prog);
    if (wbad) {
        cli_eprintf("sodnf-sim: writing %s failed: %s (nothing written there)\n", out,
                strerror(errno ? errno : EIO));
        sodnf_log_writer_abort(&lw);
        sodnf_outfile_abort(&to);
        free(items);
        free(order);
        return 1;
    }
    if (sodnf_log_writer_commit(&lw, err, sizeof err) < 0 ||
        (tf && sodnf_outfile_commit(&to, err, sizeof err) < 0)) {
        cli_eprintf("sodnf-sim: %s\n", err);
        sodnf_outfile_abort(&to);
        free(items);
        free(order);
        return 1;
    }
    for (int q = 0; q < nstage; q++)
        cli_eprintf("sodnf-sim: stage %d: classes %d-%d, %d pass%s\n", q + 1, stage[q].lo, stage[q].hi,
                    stage[q].passes, stage[q].passes > 1 ? "es" : "");
    cli_eprintf("sodnf-sim: %zu movements, %" PRIu64 " frames (%" PRIu64 " dropped) to %s in %.1f s "
                    "(planning %.1f s), seed %" PRIu64 "\n",
            no, frames, dropped, out, cli_now() - t0, t_plan, o.seed);
    for (int k = 0; k < 10; k++) {
        if (!use[k])
            continue;
        cli_eprintf("  %s %-24s %7d movements", sodnf_sim_scenario(k)->label, sodnf_sim_scenario(k)->name, per_scen[k]);
        if (infeasible[k])
            cli_eprintf(" (%d lambda combinations drawn could not grasp without a collision)", infeasible[k]);
        cli_eprintf("\n");
    }
    free(items);
            free(order);
    return 0;
}
