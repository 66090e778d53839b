/* test_pull.c — the steering pull model against seed 000: eq. 3 closed form, zero pull,
 * the §5.1 / Fig. 10 calibration targets (re-run by lib/core/calibrate.c), monotonic growth,
 * and the §6 sensitivity signs and rank order (Table 3 ranges). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "steerlab/calibrate.h"
#include "steerlab/params.h"
#include "steerlab/registry.h"
#include "steerlab/result.h"
#include "steerlab/run.h"
#include "steerlab/sensitivity.h"

/* |a − b| <= tol, printing both on failure. */
#define assert_near(a, b, tol) near_((a), (b), (tol), #a, __LINE__)
static void near_(double a, double b, double tol, const char *what, int line)
{
    if (!(fabs(a - b) <= tol))
        fail_msg("line %d: %s = %.12g, expected %.12g within %.3g", line, what, a, b, tol);
}

static const sl_model *pull(void)
{
    const sl_model *m = sl_model_find("pull");
    assert_non_null(m);
    return m;
}

static void set(const sl_model *m, double *p, const char *name, double v)
{
    sl_error err;
    int rc = sl_params_set_value(m, p, name, v, &err);
    if (rc != 0)
        fail_msg("%s", err.message);
}

static double metric(const sl_model *m, const double *p, const char *name)
{
    double met[SL_MAX_METRICS];
    sl_run_options opt;
    sl_error err;
    sl_run_options_init(&opt, m);
    int rc = sl_run(m, p, &opt, NULL, met, &err);
    if (rc != 0)
        fail_msg("%s", err.message);
    int k = sl_metric_index(m, name);
    assert_true(k >= 0);
    return met[k];
}

/* Every term but the bank switched off. */
static void bank_only(const sl_model *m, double *p)
{
    sl_params_defaults(m, p);
    set(m, p, "plysteer_cw_n", 0);
    set(m, p, "plysteer_ccw_n", 0);
    set(m, p, "camber_coeff_per_rad", 0);
    set(m, p, "kingpin_offset_mm", 0);
    set(m, p, "rack_friction_n", 0);
    set(m, p, "ars_stiffness_n_per_mm", 0);
    set(m, p, "cornering_stiffness_n_per_deg", 0);
}

/* Eq. 2–3: with only the bank, d_W = sqrt(L² + r²) − r, r = V²/(g tan θ). Evaluated here in
 * long double from the printed form; tolerance 1e-9 relative (the model uses the rationalised
 * form, the printed one loses ~1e-13 to cancellation at r ≈ 4 km). */
static void pure_bank_closed_form(void **state)
{
    (void)state;
    const sl_model *m = pull();
    double p[SL_MAX_PARAMS];
    bank_only(m, p);
    const double banks[] = {0.5, 0.7, 1.6, 2.5, -1.0};
    for (size_t i = 0; i < SL_COUNT(banks); i++) {
        set(m, p, "bank_angle_deg", banks[i]);
        long double V = 80.0L / 3.6L, th = banks[i] * 3.14159265358979323846L / 180.0L;
        long double r = V * V / (9.80665L * tanl(th)), L = 100.0L;
        long double d = r > 0 ? sqrtl(L * L + r * r) - r : -(sqrtl(L * L + r * r) + r);
        double got = metric(m, p, "wheel_pull_distance_m");
        assert_near(got, (double)d, 1e-9 * fabs((double)d));
        assert_near(metric(m, p, "bank_only_pull_distance_m"), (double)d,
                            1e-9 * fabs((double)d));
        /* eq. 22: vehicle = c/(b+c) wheel, c/(b+c) = (2700 − 1080)/2700 */
        assert_near(metric(m, p, "pull_distance_m"), 0.6 * (double)d,
                            1e-9 * fabs((double)d));
    }
    /* 0.7°: 1.213 m wheel pull for the bank alone, twice the paper's 0.58 m vehicle pull: the
     * tyre and steering terms must take a large share (see pull.md). */
    set(m, p, "bank_angle_deg", 0.7);
    assert_near(metric(m, p, "wheel_pull_distance_m"), 1.2130, 5e-4);
}

/* Zero net pulling force gives zero pull and an infinite radius, never NaN; a driving force
 * below the steering friction is held by it (quasi-static friction, §3.5). */
static void zero_pull(void **state)
{
    (void)state;
    const sl_model *m = pull();
    double p[SL_MAX_PARAMS];
    bank_only(m, p);
    set(m, p, "bank_angle_deg", 0);
    assert_true(metric(m, p, "pull_distance_m") == 0.0);
    assert_true(isinf(metric(m, p, "turning_radius_m")));
    sl_params_defaults(m, p);
    set(m, p, "bank_angle_deg", 0.1);
    set(m, p, "rack_friction_n", 2000);
    double d = metric(m, p, "pull_distance_m");
    assert_false(isnan(d));
    assert_true(d == 0.0);
}

/* §5.1 / Fig. 10: 0.58 m at 0.7° and 0.96 m at 1.6° after 100 m — the shipped defaults. */
static void defaults_hit_fig10(void **state)
{
    (void)state;
    const sl_model *m = pull();
    double p[SL_MAX_PARAMS];
    sl_params_defaults(m, p);
    /* tolerance 1e-5 m: the defaults are the calibrated values rounded to 6 digits */
    assert_near(metric(m, p, "pull_distance_m"), 0.58, 1e-5);
    set(m, p, "bank_angle_deg", 1.6);
    assert_near(metric(m, p, "pull_distance_m"), 0.96, 1e-5);
}

/* Re-runs the calibration from a perturbed start and checks it converges to the targets and to
 * the shipped defaults. */
static void calibration_converges(void **state)
{
    (void)state;
    const sl_model *m = pull();
    double base[SL_MAX_PARAMS], fit[SL_MAX_PARAMS], def[SL_MAX_PARAMS];
    sl_params_defaults(m, def);
    sl_params_defaults(m, base);
    set(m, base, "plysteer_cw_n", 150);
    set(m, base, "cornering_stiffness_n_per_deg", 1500);
    const char *free_names[] = {"plysteer_cw_n", "cornering_stiffness_n_per_deg"};
    sl_calib_target t[2] = {
        {.metric = "pull_distance_m", .value = 0.58, .set = {{"bank_angle_deg", 0.7}}, .nset = 1},
        {.metric = "pull_distance_m", .value = 0.96, .set = {{"bank_angle_deg", 1.6}}, .nset = 1},
    };
    sl_calib_result r;
    sl_error err;
    int rc = sl_calibrate(m, base, free_names, 2, t, 2, NULL, fit, &r, &err);
    if (rc != 0)
        fail_msg("%s", err.message);
    printf("calibration: plysteer_cw_n = %.6g N, cornering_stiffness_n_per_deg = %.6g N/deg, "
           "residuals %.3g m, %.3g m, %d runs, condition %.3g\n",
           r.x[0], r.x[1], r.residual[0], r.residual[1], r.nfev, r.cond);
    assert_near(r.residual[0], 0, 1e-9);
    assert_near(r.residual[1], 0, 1e-9);
    int i0 = sl_param_index(m, "plysteer_cw_n"), i1 = sl_param_index(m, "cornering_stiffness_n_per_deg");
    assert_near(fit[i0], def[i0], 1e-4 * fabs(def[i0]));
    assert_near(fit[i1], def[i1], 1e-4 * fabs(def[i1]));
}

/* Fig. 10 / Fig. 13a: the pull grows with the moving distance and with the bank angle. */
static void monotonic(void **state)
{
    (void)state;
    const sl_model *m = pull();
    double p[SL_MAX_PARAMS];
    sl_params_defaults(m, p);
    double prev = -1;
    for (double b = 0.5; b <= 2.5001; b += 0.2) {
        set(m, p, "bank_angle_deg", b);
        double d = metric(m, p, "pull_distance_m");
        assert_true(d > prev);
        prev = d;
    }
    sl_params_defaults(m, p);
    sl_series s;
    sl_series_init(&s, m->nchannels);
    sl_sink sink = sl_series_sink(&s);
    sl_run_options opt;
    sl_run_options_init(&opt, m);
    double met[SL_MAX_METRICS];
    sl_error err;
    assert_int_equal(sl_run(m, p, &opt, &sink, met, &err), 0);
    assert_int_equal((long)s.len, sl_frame_count(opt.duration_s, opt.sample_rate_hz));
    int c = sl_channel_index(m, "pull_distance_m");
    for (size_t k = 1; k < s.len; k++)
        assert_true(s.values[k * s.nch + c] > s.values[(k - 1) * s.nch + c]);
    /* the last frame is at 4.5 s = 100 m: the metric (distance_m = 100) */
    assert_near(s.values[(s.len - 1) * s.nch + c], met[sl_metric_index(m, "pull_distance_m")],
                        1e-12);
    sl_series_free(&s);
}

/* §6, Table 3: sensitivities by the signed reading of eq. 23 (lib/doe/sensitivity.c) over the
 * Table 3 ranges with 11 levels. The paper: rack friction −0.271, ARS −0.177, camber −0.071,
 * kingpin −0.01, caster ≈ 0. Asserted: the signs and the rank order by magnitude; the
 * magnitudes are compared in pull.md (the model gives larger friction terms). */
static void sensitivity_table3(void **state)
{
    (void)state;
    const sl_model *m = pull();
    double p[SL_MAX_PARAMS];
    sl_params_defaults(m, p);
    const char *names[] = {"bank_angle_deg", "caster_deg", "kingpin_deg", "camber_deg",
                           "rack_friction_n", "ars_stiffness_n_per_mm"};
    const double lo[] = {0.5, 2, 5.5, -3.5, 60, 0}, step[] = {0.2, 0.5, 1.5, 0.5, 20, 3};
    const double paper[] = {NAN, 0, -0.01, -0.071, -0.271, -0.177};
    double s[6];
    for (int i = 0; i < 6; i++) {
        double lv[11], mean;
        sl_error err;
        for (int k = 0; k < 11; k++)
            lv[k] = lo[i] + step[i] * k;
        int rc = sl_sensitivity_oat(m, p, names[i], lv, 11, "pull_distance_m", NULL, NULL, NULL,
                                    NULL, &mean, &err);
        if (rc != 0)
            fail_msg("%s", err.message);
        s[i] = mean;
        printf("sensitivity %-24s model %+.4f   paper %+.3f\n", names[i], mean, paper[i]);
    }
    assert_true(s[0] > 0);          /* bank: pull grows with bank */
    assert_true(s[4] < 0);          /* rack friction */
    assert_true(s[5] < 0);          /* ARS */
    assert_true(s[3] < 0);          /* camber */
    assert_true(s[2] < 0);          /* kingpin */
    assert_true(fabs(s[4]) > fabs(s[5]));
    assert_true(fabs(s[5]) > fabs(s[3]));
    assert_true(fabs(s[3]) > fabs(s[2]));
    assert_true(fabs(s[2]) > fabs(s[1])); /* caster the smallest: "hardly any influence" */
    assert_true(fabs(s[1]) < 0.02);
}

/* Large radius: at a bank of 1e-6° the rationalised eq. 21 still gives L²/(2r) to 1e-9, where
 * the printed form would lose every digit. */
static void large_radius(void **state)
{
    (void)state;
    const sl_model *m = pull();
    double p[SL_MAX_PARAMS];
    bank_only(m, p);
    set(m, p, "bank_angle_deg", 1e-6);
    double V = 80 / 3.6, r = V * V / (9.80665 * tan(1e-6 * 3.14159265358979323846 / 180));
    double d = metric(m, p, "wheel_pull_distance_m");
    assert_near(d, 100.0 * 100.0 / (2 * r), 1e-9 * 100.0 * 100.0 / (2 * r));
}

/* Fixed control: the holding torque without friction grows with the bank; friction can hold a
 * small pull entirely (0), never reverse it. */
static void holding_torque(void **state)
{
    (void)state;
    const sl_model *m = pull();
    double p[SL_MAX_PARAMS];
    sl_params_defaults(m, p);
    double t07 = metric(m, p, "holding_torque_no_friction_nm");
    set(m, p, "bank_angle_deg", 1.6);
    double t16 = metric(m, p, "holding_torque_no_friction_nm");
    assert_true(t16 > t07 && t07 > 0);
    double wf = metric(m, p, "holding_torque_nm");
    assert_true(wf >= 0 && wf <= t16);
    set(m, p, "rack_friction_n", 0);
    set(m, p, "ars_stiffness_n_per_mm", 0);
    assert_near(metric(m, p, "holding_torque_nm"), t16, 1e-12);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(pure_bank_closed_form), cmocka_unit_test(zero_pull),
        cmocka_unit_test(defaults_hit_fig10),    cmocka_unit_test(calibration_converges),
        cmocka_unit_test(monotonic),             cmocka_unit_test(sensitivity_table3),
        cmocka_unit_test(large_radius),          cmocka_unit_test(holding_torque),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
