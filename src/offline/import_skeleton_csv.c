/*
 * Skeletons as CSV (a row a frame, <Joint>_x/_y/_z columns in the joint
 * names of --joint-set, optional _state/_conf): the recording format
 * "csv", not the tables the tools write (src/offline/csv.c).
 */
#include "import_internal.h"

/* Tracking state of one joint in one frame, from its optional columns. */
static int state_value(const char *v, int *out)
{
    if (!strcmp(v, "2") || !strcasecmp(v, "tracked"))
        *out = SODNF_JOINT_TRACKED;
    else if (!strcmp(v, "1") || !strcasecmp(v, "inferred"))
        *out = SODNF_JOINT_INFERRED;
    else if (!strcmp(v, "0") || !strcasecmp(v, "not_tracked") || !v[0])
        *out = SODNF_JOINT_NOT_TRACKED;
    else
        return -1;
    return 0;
}

int csv_file(const char *path, const opts_t *o, set_t *s)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        REFUSE(s, "%s: %s", path, strerror(errno));
        return -1;
    }
    enum { LINE_MAX_BYTES = 1 << 16 };
    char *line = grow(s, NULL, LINE_MAX_BYTES, 1);
    if (!line) {
        fclose(f);
        return -1;
    }
    enum { MAXC = 4 + 5 * SODNF_REMAP_MAX + 8 };
    char *fl[MAXC + 1];
    /* per column: what it holds */
    enum { C_TIME, C_LABEL, C_DEMO, C_POS, C_STATE, C_CONF, C_VIS, C_OTHER };
    int kind[MAXC], cj[MAXC], ca[MAXC];
    int lineno = 0, ncol = 0, first_demo = s->n;
    const sodnf_joint_set_t *set = o->joint_set[0] ? sodnf_joints_by_name(o->joint_set) : NULL;
    /* another tracker's joint set, carried as Kinect v2 (remap.h) */
    const sodnf_remap_t *rm = o->joint_set[0] && !set ? sodnf_remap_by_name(o->joint_set) : NULL;
    if (rm)
        set = sodnf_joints_get(SODNF_JOINT_SET_KINECT_V2);
    int have_src[SODNF_REMAP_MAX] = {0};
    demo_t *d = NULL;
    int cap = 0, rc = -1;
    double t0 = NAN, tprev = NAN;
    char cur[1024] = "", cur_demo[64] = "";
    int have_col[SODNF_JOINTS_MAX] = {0}, ti = -1, li = -1, di = -1;
    while (fgets(line, LINE_MAX_BYTES, f)) {
        lineno++;
        size_t l = strlen(line);
        if (l == LINE_MAX_BYTES - 1 && line[l - 1] != '\n') {
            REFUSE(s, "%s:%d: line longer than %d bytes", path, lineno, LINE_MAX_BYTES - 1);
            goto done;
        }
        while (l && (line[l - 1] == '\n' || line[l - 1] == '\r'))
            line[--l] = 0;
        char *ln = line;
        if (lineno == 1 && (unsigned char)ln[0] == 0xEF && (unsigned char)ln[1] == 0xBB &&
            (unsigned char)ln[2] == 0xBF)
            ln += 3; /* a spreadsheet's UTF-8 byte order mark */
        if (!ln[0] || ln[0] == '#')
            continue;
        int nf = sodnf_csv_split(ln, fl, MAXC);
        if (nf < 0) {
            REFUSE(s, "%s:%d: a quote is not closed", path, lineno);
            goto done;
        }
        if (!ncol) {
            /* the header: time, label, optional demo, <Joint>_x/_y/_z and
             * optional <Joint>_state or _conf, in any order; other columns
             * are ignored */
            if (nf >= MAXC) {
                REFUSE(s, "%s:%d: more than %d columns", path, lineno, MAXC - 1);
                goto done;
            }
            /* the set whose names are every <Joint>_x/_y/_z column's:
             * Kinect v2, v1, then OpenNI and MediaPipe (remap.h) */
            for (int pass = 0; pass < 4 && !set; pass++) {
                const sodnf_joint_set_t *cand =
                    pass < 2 ? sodnf_joints_get(pass ? SODNF_JOINT_SET_KINECT_V1 : SODNF_JOINT_SET_KINECT_V2) : NULL;
                const sodnf_remap_t *rc = pass >= 2 ? sodnf_remap_get(pass == 2 ? SODNF_REMAP_OPENNI : SODNF_REMAP_MEDIAPIPE) : NULL;
                int hits = 0, miss = 0;
                for (int c = 0; c < nf; c++) {
                    char nm[128];
                    snprintf(nm, sizeof nm, "%s", fl[c]);
                    char *us = strrchr(nm, '_');
                    if (!us || (strcmp(us, "_x") && strcmp(us, "_y") && strcmp(us, "_z")))
                        continue;
                    *us = 0;
                    if (cand ? sodnf_joints_find(cand, nm) >= 0 : sodnf_remap_find(rc, nm) >= 0)
                        hits++;
                    else
                        miss++;
                }
                if (hits && !miss) {
                    set = cand ? cand : sodnf_joints_get(SODNF_JOINT_SET_KINECT_V2);
                    rm = rc;
                }
            }
            if (!set) {
                REFUSE(s, "%s:%d: the <Joint>_x/_y/_z columns are not all joints of one set "
                                "(Kinect v2, Kinect v1, OpenNI or MediaPipe names, see --help), or there are "
                                "none; give --joint-set",
                        path, lineno);
                goto done;
            }
            /* a column named twice: which of the two is meant cannot be
             * known, so the file is refused (names compared as they are
             * matched: case and the joint names' spellings aside) */
            for (int c = 0; c < nf; c++)
                for (int c2 = 0; c2 < c; c2++)
                    if (!strcasecmp(fl[c], fl[c2]) && fl[c][0]) {
                        char safe[64];
                        REFUSE(s, "%s:%d: column '%s' given twice (columns %d and %d)", path, lineno,
                               sodnf_text_safe(fl[c], safe, sizeof safe), c2 + 1, c + 1);
                        goto done;
                    }
            int seen_axis[SODNF_REMAP_MAX > SODNF_JOINTS_MAX ? SODNF_REMAP_MAX : SODNF_JOINTS_MAX][6] = {{0}};
            for (int c = 0; c < nf; c++) {
                kind[c] = C_OTHER;
                char nm[128];
                snprintf(nm, sizeof nm, "%s", fl[c]);
                if (!strcmp(nm, "time")) {
                    kind[c] = C_TIME;
                    ti = c;
                    continue;
                }
                if (!strcmp(nm, "label")) {
                    kind[c] = C_LABEL;
                    li = c;
                    continue;
                }
                if (!strcmp(nm, "demo")) {
                    kind[c] = C_DEMO;
                    di = c;
                    continue;
                }
                char *us = strrchr(nm, '_');
                if (!us)
                    continue;
                *us = 0;
                int j = rm ? sodnf_remap_find(rm, nm) : sodnf_joints_find(set, nm);
                if (j < 0)
                    continue;
                cj[c] = j;
                /* two spellings of one joint (JOINT_LEFT_HAND_x and LeftHand_x) */
                int slot = !strcmp(us + 1, "x") ? 0 : !strcmp(us + 1, "y") ? 1 : !strcmp(us + 1, "z") ? 2
                         : !strcmp(us + 1, "state") ? 3 : !strcmp(us + 1, "conf") || !strcmp(us + 1, "confidence") ? 4
                         : !strcmp(us + 1, "visibility") ? 5 : -1;
                if (slot >= 0 && seen_axis[j][slot]++) {
                    char safe[64];
                    REFUSE(s, "%s:%d: column '%s' is a second column for the same joint and axis", path, lineno,
                           sodnf_text_safe(fl[c], safe, sizeof safe));
                    goto done;
                }
                if (!strcmp(us + 1, "x") || !strcmp(us + 1, "y") || !strcmp(us + 1, "z")) {
                    kind[c] = C_POS;
                    ca[c] = us[1] - 'x';
                    if (rm)
                        have_src[j] |= 1 << ca[c];
                    else
                        have_col[j] |= 1 << ca[c];
                } else if (!strcmp(us + 1, "state"))
                    kind[c] = C_STATE;
                else if (!strcmp(us + 1, "conf") || !strcmp(us + 1, "confidence"))
                    kind[c] = C_CONF;
                else if (!strcmp(us + 1, "visibility"))
                    kind[c] = C_VIS;
            }
            if (rm) {
                /* a Kinect joint has its columns when all its sources do */
                for (int k = 0; k < 25; k++) {
                    int src[4], ok = 1;
                    sodnf_remap_sources(rm, k, src);
                    for (int i = 0; i < 4 && src[i] >= 0; i++)
                        ok &= have_src[src[i]] == 7;
                    have_col[k] = src[0] >= 0 && ok ? 7 : 0;
                }
            }
            if (ti < 0 || li < 0) {
                REFUSE(s, "%s:%d: the header needs a 'time' and a 'label' column", path, lineno);
                goto done;
            }
            /* every joint the arm's angles and the trunk frame need */
            char missing[1024];
            list_missing(set, rm, o->arm, rm ? have_src : have_col, 1, missing, sizeof missing);
            if (missing[0]) {
                REFUSE(s, "%s:%d: missing column%s for %s: %s", path, lineno,
                        strchr(missing, ',') ? "s" : "", arms_phrase(o->arm), missing);
                goto done;
            }
            ncol = nf;
            continue;
        }
        if (nf != ncol) {
            REFUSE(s, "%s:%d: %d fields, the header has %d", path, lineno, nf, ncol);
            goto done;
        }
        char *e;
        double t = strtod(fl[ti], &e);
        if (e == fl[ti] || *e || !isfinite(t)) {
            char safe[64];
            REFUSE(s, "%s:%d: time '%s' is not a number of seconds", path, lineno,
                   sodnf_text_safe(fl[ti], safe, sizeof safe));
            goto done;
        }
        /* the log's clock is int64 microseconds: 1e9 s (31 years) is far
         * beyond any recording, and t * 1e6 stays exact there */
        if (fabs(t) > SODNF_IMPORT_MAX_SECONDS) {
            REFUSE(s, "%s:%d: time %g s is beyond the clock's range (|t| <= %g s)", path, lineno, t,
                   SODNF_IMPORT_MAX_SECONDS);
            goto done;
        }
        /* a new demonstration at each change of label (or of demo) and at
         * each file */
        const char *dv = di >= 0 ? fl[di] : "";
        if (!d || strcmp(fl[li], cur) != 0 || strcmp(dv, cur_demo) != 0) {
            if (!(d = add_demo(s)))
                goto done;
            size_t ll = strlen(fl[li]);
            if (ll >= sizeof d->label)
                ll = sizeof d->label - 1;
            memcpy(d->label, fl[li], ll);
            d->label[ll] = 0;
            snprintf(d->source, sizeof d->source, "%s:%d", path, lineno);
            snprintf(cur, sizeof cur, "%s", fl[li]);
            snprintf(cur_demo, sizeof cur_demo, "%s", dv);
            cap = 0;
            t0 = t;
        }
        if (t < t0) {
            REFUSE(s, "%s:%d: time %g goes back before its demonstration's start %g", path,
                    lineno, t, t0);
            goto done;
        }
        if (d->nf && t <= tprev) {
            REFUSE(s, "%s:%d: time %.9g s %s the previous frame's (%.9g s): frames need increasing times", path,
                   lineno, t, t == tprev ? "repeats" : "goes back from", tprev);
            goto done;
        }
        tprev = t;
        if (d->nf == cap) {
            cap = cap ? 2 * cap : 64;
            sodnf_joints_frame_t *nfp = grow(s, d->f, (size_t)cap, sizeof(sodnf_joints_frame_t));
            if (!nfp)
                goto done;
            d->f = nfp;
        }
        sodnf_joints_frame_t *fr = &d->f[d->nf++];
        memset(fr, 0, sizeof *fr);
        fr->utime = (int64_t)llround((t - t0) * 1e6);
        fr->body_id = 1;
        fr->joint_set = set->id;
        fr->num_joints = set->num_joints;
        /* a joint is tracked when all three coordinates are numbers, unless
         * its state or confidence column says less */
        int axes[SODNF_REMAP_MAX] = {0}, st[SODNF_REMAP_MAX];
        double raw[SODNF_REMAP_MAX][3] = {{0}};
        for (int j = 0; j < SODNF_REMAP_MAX; j++)
            st[j] = SODNF_JOINT_TRACKED;
        for (int c = 0; c < nf; c++) {
            if (kind[c] == C_POS) {
                if (!fl[c][0])
                    continue; /* missing */
                double v = strtod(fl[c], &e);
                if (e == fl[c] || *e) {
                    REFUSE(s, "%s:%d: '%s' is not a number", path, lineno, fl[c]);
                    goto done;
                }
                if (!isfinite(v)) {
                    s->c.nan_joints++;
                    continue;
                }
                raw[cj[c]][ca[c]] = v;
                axes[cj[c]] |= 1 << ca[c];
            } else if (kind[c] == C_STATE) {
                int v;
                if (state_value(fl[c], &v) < 0) {
                    REFUSE(s, "%s:%d: state '%s' is not 0/1/2 or not_tracked/inferred/tracked",
                            path, lineno, fl[c]);
                    goto done;
                }
                if (v < st[cj[c]])
                    st[cj[c]] = v;
            } else if (kind[c] == C_CONF) {
                double v = strtod(fl[c], &e);
                if (fl[c][0] && (e == fl[c] || *e || !(v >= 0 && v <= 1))) {
                    REFUSE(s, "%s:%d: confidence '%s' is not in [0, 1]", path, lineno, fl[c]);
                    goto done;
                }
                int sv = !fl[c][0] ? SODNF_JOINT_TRACKED : v >= 0.5 ? SODNF_JOINT_TRACKED
                                                          : v >= 0.2 ? SODNF_JOINT_INFERRED
                                                                     : SODNF_JOINT_NOT_TRACKED;
                if (sv < st[cj[c]])
                    st[cj[c]] = sv;
            } else if (kind[c] == C_VIS) {
                double v = strtod(fl[c], &e);
                if (fl[c][0] && (e == fl[c] || *e || !isfinite(v))) {
                    REFUSE(s, "%s:%d: visibility '%s' is not a number", path, lineno, fl[c]);
                    goto done;
                }
                if (fl[c][0] && !(v >= 0 && v <= 1)) { /* a probability */
                    REFUSE(s, "%s:%d: visibility %s is not in [0, 1]", path, lineno, fl[c]);
                    goto done;
                }
                if (fl[c][0] && v < o->min_visibility)
                    st[cj[c]] = SODNF_JOINT_NOT_TRACKED;
            }
        }
        int nj = rm ? rm->num_joints : set->num_joints;
        for (int j = 0; j < nj; j++)
            if (axes[j] != 7)
                st[j] = SODNF_JOINT_NOT_TRACKED;
        if (rm) {
            int64_t ut = fr->utime;
            sodnf_remap_to_v2(rm, (const double(*)[3])raw, st, fr);
            fr->utime = ut;
            fr->body_id = 1;
        } else
            for (int j = 0; j < nj && j < SODNF_JOINTS_MAX; j++) {
                for (int a = 0; a < 3; a++)
                    fr->position[j][a] = (float)raw[j][a];
                fr->state[j] = (int8_t)st[j];
            }
    }
    if (ferror(f)) {
        REFUSE(s, "%s: %s", path, strerror(errno));
        goto done;
    }
    if (!ncol) {
        REFUSE(s, "%s: empty (no header row)", path);
        goto done;
    }
    if (finish_file(path, o, s, first_demo, set, have_col, rm ? rm->name : NULL,
                    rm && rm->id == SODNF_REMAP_MEDIAPIPE ? 1.0 : 0, 0) < 0 ||
        ((!rm || rm->id != SODNF_REMAP_MEDIAPIPE) && check_facing(path, o, s, first_demo, set) < 0))
        goto done;
    s->c.files++;
    rc = 0;
done:
    free(line);
    fclose(f);
    return rc;
}

int sodnf_imp_read_csv(const char *path, set_t *s) { return csv_file(path, &s->o, s); }
