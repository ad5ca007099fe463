/*
 * sodnf-mark: a person at the robot marks demonstrations by hand, with any
 * tracker: one sodnf_marker_t on the marker channel, then exit.
 *
 *   sodnf-mark start LABEL [--body N] [-u URL] [--channel CH]
 *   sodnf-mark end | cancel [--body N] [-u URL] [--channel CH]
 *
 * --body 0 (the default) means "the body the daemon follows, whichever it
 * is": the person marking rarely knows the tracker's ids. cancel drops the
 * open demonstration (nothing is presented; the daemon counts it as
 * segment.cancelled).
 */
#include <errno.h>
#include <inttypes.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include <lcm/lcm.h>

#include "cli.h"
#include "sodnf/lcm/msg.h"
#include "sodnf/segment.h"

static const char usage[] =
    "usage: sodnf-mark start LABEL [--body N] [-u URL] [--channel CH]\n"
    "       sodnf-mark end | cancel [--body N] [-u URL] [--channel CH]\n"
    "  publishes one demonstration marker (sodnf_marker_t) and exits: start opens a\n"
    "  demonstration labelled LABEL (analysis only: the field never sees it; '' for none), end closes\n"
    "  it (the daemon presents it), cancel takes it back (dropped, counted)\n"
    "\n"
    "options:\n"
    "  --body N     the tracker's body id; 0 (default): the body the daemon follows\n"
    "  -u URL       the LCM URL (default LCM's own, or $LCM_DEFAULT_URL)\n"
    "  --channel CH  the daemon's marker_channel (default SODNF_MARKER)\n";

int main(int argc, char **argv)
{
    const char *url = NULL, *channel = SODNF_MSG_CH_MARKER, *what = NULL, *label = NULL;
    uint64_t body = 0;
    cli_spec_t spec = {"sodnf-mark", usage, NULL, NULL, 0, NULL};
    cli_t c;
    if (cli_begin(&c, &spec, argc, argv) != 0)
        return cli_exit(&c);
    while (cli_more(&c)) {
        const char *v = NULL;
        if (cli_opt(&c, "u", &url) || cli_opt(&c, "channel", &channel) || cli_opt_u64(&c, "body", &body))
            continue;
        if (cli_positional(&c, &v)) {
            if (!what)
                what = v;
            else if (!label)
                label = v;
            else
                cli_fail(&c, "'%s': one event and at most one label", v);
            continue;
        }
        cli_param(&c);
    }
    int event = 0;
    if (what && !strcmp(what, "start"))
        event = SODNF_SEGMENT_MARK_START;
    else if (what && !strcmp(what, "end"))
        event = SODNF_SEGMENT_MARK_END;
    else if (what && !strcmp(what, "cancel"))
        event = SODNF_SEGMENT_MARK_CANCEL;
    if (!c.failed && !event)
        cli_fail(&c, "give start LABEL, end or cancel (see --help)");
    if (!c.failed && event != SODNF_SEGMENT_MARK_START && label)
        cli_fail(&c, "only start takes a label");
    /* a forgotten label would give a demonstration no analysis can place:
     * an unlabelled one is asked for by name ('') */
    if (!c.failed && event == SODNF_SEGMENT_MARK_START && !label)
        cli_fail(&c, "start needs a LABEL ('' for an unlabelled demonstration)");
    if (!c.failed && channel && !channel[0])
        cli_fail(&c, "--channel: empty");
    if (cli_end(&c) != 0)
        return cli_exit(&c);
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    int64_t utime = (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
    unsigned char buf[4096];
    int len = sodnf_msg_encode_marker(utime, (int64_t)body, event, label ? label : "", buf, sizeof buf);
    if (len < 0) {
        cli_eprintf("sodnf-mark: the label is too long for one message\n");
        cli_free(&c);
        return 2;
    }
    lcm_t *lcm = lcm_create(url);
    if (!lcm) {
        cli_eprintf("sodnf-mark: cannot open LCM %s\n", url ? url : "(default URL)");
        cli_free(&c);
        return 1;
    }
    int rc = lcm_publish(lcm, channel, buf, (unsigned)len);
    lcm_destroy(lcm);
    if (rc != 0) {
        cli_eprintf("sodnf-mark: publishing on %s failed\n", channel);
        cli_free(&c);
        return 1;
    }
    cli_eprintf("sodnf-mark: %s%s%s%s for body %" PRIu64 "%s on %s\n", what, label ? " '" : "", label ? label : "",
                label ? "'" : "", body, body ? "" : " (the followed one)", channel);
    cli_free(&c);
    return 0;
}
