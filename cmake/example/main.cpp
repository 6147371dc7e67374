// SPDX-License-Identifier: BSD-2-Clause
// Copyright (c) 2026 The dltcal authors
//
// Uses both libraries from C++: the workflow library's Rodrigues rotation
// and AprilTag detector, the core's DLT on 12 points seen by a known
// camera. Prints the versions, the recovered intrinsics and
// "example: ok", or the first thing that went wrong and exits 1.
#include <dltcal.h>
#include <dltcal_workflow.h>

#include <cmath>
#include <cstdio>
#include <vector>

namespace {

const double fx = 800, fy = 780, cx = 320, cy = 240;

// Pixels of world points through K [R | t] (no lens distortion).
dltcal_point2 project(const double R[3][3], const double t[3],
                      const dltcal_point3 &X)
{
    double c[3];
    for (int i = 0; i < 3; i++)
        c[i] = R[i][0] * X.x + R[i][1] * X.y + R[i][2] * X.z + t[i];
    dltcal_point2 p = {fx * c[0] / c[2] + cx, fy * c[1] / c[2] + cy};
    return p;
}

int fail(const char *what, int status)
{
    std::printf("example: %s: %s\n", what, dltcal_strerror(status));
    return 1;
}

} // namespace

int main()
{
    std::printf("dltcal %s (header %s)\n", dltcal_version(),
                DLTCAL_VERSION_STRING);
    const double r[3] = {0.1, -0.2, 0.05}, t[3] = {0.2, -0.1, 5};
    double R[3][3];
    dltcal_rodrigues_to_matrix(r, R);

    std::vector<dltcal_point3> world;
    std::vector<dltcal_point2> image;
    for (int i = 0; i < 12; i++) {
        dltcal_point3 X = {(i % 3) - 1.0, ((i / 3) % 2) - 0.5,
                           (i / 6) + 0.3 * (i % 2)};
        world.push_back(X);
        image.push_back(project(R, t, X));
    }
    dltcal_projection P;
    int s = dltcal_estimate(world.size(), world.data(), image.data(), &P, NULL);
    if (s != DLTCAL_OK)
        return fail("dltcal_estimate", s);
    dltcal_camera cam;
    s = dltcal_decompose(&P, &cam, NULL);
    if (s != DLTCAL_OK)
        return fail("dltcal_decompose", s);
    std::printf("fx %.6f fy %.6f cx %.6f cy %.6f\n", cam.fx, cam.fy, cam.cx,
                cam.cy);
    double err = std::fabs(cam.fx - fx) + std::fabs(cam.fy - fy) +
                 std::fabs(cam.cx - cx) + std::fabs(cam.cy - cy);
    if (!(err <= 1e-6)) {
        std::printf("example: the intrinsics are off by %g\n", err);
        return 1;
    }

    dltcal_error e = {};
    dltcal_detector *d = NULL;
    s = dltcal_detector_create(NULL, &d, &e);
    if (s != DLTCAL_OK) {
        std::printf("example: dltcal_detector_create: %s\n", e.message);
        return 1;
    }
    dltcal_detector_free(d);
    std::printf("detector: %s\n", dltcal_tag_family_name(0));
    std::printf("example: ok\n");
    return 0;
}
