#include "sodnf/sol.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "kernels.h"

struct sodnf_sol {
    int n_obs, n_som;
    size_t stride;
    float *a;      /* n_som columns of stride floats */
    float *c, *z;  /* stride floats each */
    double *dq, *aa; /* per active column: a.qhat and a.a, n_som each */
};

static void *alloc_aligned(size_t bytes)
{
    size_t rounded = (bytes + KERN_ALIGN - 1) / KERN_ALIGN * KERN_ALIGN;
    void *p = aligned_alloc(KERN_ALIGN, rounded ? rounded : KERN_ALIGN);
    if (p)
        memset(p, 0, rounded);
    return p;
}

int sodnf_sol_n_obs(const sodnf_sol_t *s) { return s->n_obs; }
int sodnf_sol_n_som(const sodnf_sol_t *s) { return s->n_som; }
size_t sodnf_sol_stride(const sodnf_sol_t *s) { return s->stride; }
const float *sodnf_sol_column(const sodnf_sol_t *s, int j) { return s->a + (size_t)j * s->stride; }
const float *sodnf_sol_last_z(const sodnf_sol_t *s) { return s->z; }

void sodnf_sol_destroy(sodnf_sol_t *s)
{
    if (!s)
        return;
    free(s->a);
    free(s->c);
    free(s->z);
    free(s->dq);
    free(s->aa);
    free(s);
}

sodnf_sol_t *sodnf_sol_create(int n_obs, int n_som)
{
    if (n_obs < 1 || n_som < 1)
        return NULL;
    sodnf_sol_t *s = calloc(1, sizeof *s);
    if (!s)
        return NULL;
    s->n_obs = n_obs;
    s->n_som = n_som;
    s->stride = ((size_t)n_obs + KERN_LANES - 1) / KERN_LANES * KERN_LANES;
    s->a = alloc_aligned(sizeof(float) * s->stride * (size_t)n_som);
    s->c = alloc_aligned(sizeof(float) * s->stride);
    s->z = alloc_aligned(sizeof(float) * s->stride);
    s->dq = malloc(sizeof(double) * (size_t)n_som);
    s->aa = malloc(sizeof(double) * (size_t)n_som);
    if (!s->a || !s->c || !s->z || !s->dq || !s->aa)
        goto fail;
    return s;
fail:
    sodnf_sol_destroy(s);
    return NULL;
}

static void normalise_column(sodnf_sol_t *s, float *col)
{
    double n = sqrt(sodnf_kern_sumsq(col, s->stride));
    if (n > 0)
        sodnf_kern_scale(col, (float)(1.0 / n), s->stride);
}

static void init_with(sodnf_sol_t *s, sodnf_rng_t *rng, int gaussian)
{
    for (int j = 0; j < s->n_som; j++) {
        float *col = s->a + (size_t)j * s->stride;
        for (int i = 0; i < s->n_obs; i++)
            col[i] = (float)(gaussian ? sodnf_rng_normal(rng) : sodnf_rng_uniform(rng));
        normalise_column(s, col);
    }
}

void sodnf_sol_init_uniform(sodnf_sol_t *s, sodnf_rng_t *rng) { init_with(s, rng, 0); }
void sodnf_sol_init_gaussian(sodnf_sol_t *s, sodnf_rng_t *rng) { init_with(s, rng, 1); }

void sodnf_sol_get_weights(const sodnf_sol_t *s, float *out)
{
    for (int j = 0; j < s->n_som; j++)
        memcpy(out + (size_t)j * s->n_obs, s->a + (size_t)j * s->stride,
               sizeof(float) * (size_t)s->n_obs);
}

void sodnf_sol_set_weights(sodnf_sol_t *s, const float *in)
{
    for (int j = 0; j < s->n_som; j++)
        memcpy(s->a + (size_t)j * s->stride, in + (size_t)j * s->n_obs,
               sizeof(float) * (size_t)s->n_obs);
}

void sodnf_sol_step(sodnf_sol_t *s, const float *qhat, const double *up, const int *active, int n_active,
              double k_bp, double C_som, double eta, double *s_out)
{
    size_t m = s->stride;
    /* One read of each active column gives c and what the renormalisation
     * after the Hebbian update needs: |a_j + g q|^2 = a.a + 2g a.q + g^2 q.q */
    memset(s->c, 0, sizeof(float) * m);
    int k = 0;
    /* the active neurons are mostly one run: four adjacent columns at a
     * time read and write c once */
    while (k < n_active) {
        int j = active[k];
        if (k + 4 <= n_active && active[k + 3] == j + 3) {
            float al[4] = {(float)up[j], (float)up[j + 1], (float)up[j + 2], (float)up[j + 3]};
            sodnf_kern_gather4(s->c, al, s->a + (size_t)j * m, m, qhat, m, &s->dq[k], &s->aa[k]);
            k += 4;
        } else {
            sodnf_kern_gather(s->c, (float)up[j], s->a + (size_t)j * m, qhat, m, &s->dq[k], &s->aa[k]);
            k++;
        }
    }
    double cn = sqrt(sodnf_kern_sumsq(s->c, m));
    /* c^ is 0 when nothing is active: z = qhat, no NaN from 0/0 */
    float g = cn > 0 ? (float)(k_bp / cn) : 0.0f;
    for (size_t i = 0; i < m; i++)
        s->z[i] = qhat[i] - g * s->c[i];
    if (eta == 0 || n_active == 0) {
        sodnf_kern_dots(s->a, m, s->n_som, s->z, s_out);
    } else {
        /* Inactive runs through sodnf_kern_dots; each active column's dot and
         * Hebbian update in one pass (its renormalisation factor is known
         * from the gather): the weights are read once per step, not twice
         * for the active ones. */
        double qq = sodnf_kern_sumsq(qhat, m);
        int from = 0;
        for (k = 0; k < n_active; k++) {
            int j = active[k];
            if (j > from)
                sodnf_kern_dots(s->a + (size_t)from * m, m, j - from, s->z, s_out + from);
            float *col = s->a + (size_t)j * m;
            double h = eta * up[j];
            double n2 = s->aa[k] + 2 * h * s->dq[k] + h * h * qq;
            if (n2 > 1e-12 * (s->aa[k] + h * h * qq)) {
                sodnf_kern_dot_update(col, s->z, (float)h, qhat, (float)(1.0 / sqrt(n2)), m, &s_out[j]);
            } else {
                /* a_j was (almost) exactly -h qhat: the update points it
                 * along qhat, so that is the unit column it becomes */
                sodnf_kern_dots(col, m, 1, s->z, &s_out[j]);
                double qn = sqrt(qq);
                for (size_t i = 0; i < m; i++)
                    col[i] = qn > 0 ? (float)(qhat[i] / qn) : col[i];
            }
            from = j + 1;
        }
        if (from < s->n_som)
            sodnf_kern_dots(s->a + (size_t)from * m, m, s->n_som - from, s->z, s_out + from);
    }
    double mean = 0;
    for (int j = 0; j < s->n_som; j++)
        mean += s_out[j];
    mean /= s->n_som;
    for (int j = 0; j < s->n_som; j++)
        s_out[j] = C_som * (s_out[j] - mean);
}

double sodnf_sol_stream_sum(const float *x, size_t n) { return sodnf_kern_sum(x, n); }

const char *sodnf_sol_kernel_variant(void) { return sodnf_kern_variant(); }
