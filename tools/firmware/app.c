/* app.c: the firmware program. It links the core with a static set of
 * points and calls estimate, decompose and calibrate: that it links at all
 * proves the core needs no heap, no stdio and no symbol the target lacks.
 * The results go to `fw_result` for a debugger (or an emulator) to read;
 * main returns 0 when they match the camera the points were made with. */
#include "dltcal.h"
#include "points.h"

typedef struct {
    int status[3];          /* estimate, decompose, calibrate */
    dltcal_camera dlt, refined;
    double rms_px;
} fw_result_t;

volatile fw_result_t fw_result;

static double absd(double x) { return x < 0 ? -x : x; }

int main(void)
{
    dltcal_projection P;
    dltcal_camera dlt, cam;
    dltcal_report rep;
    int st[3];
    st[0] = dltcal_estimate(FW_N, fw_world, fw_image, &P, &rep);
    st[1] = dltcal_decompose(&P, &dlt, 0);
    st[2] = dltcal_calibrate(FW_N, fw_world, fw_image, 0, &cam, &rep);
    for (int i = 0; i < 3; i++)
        fw_result.status[i] = st[i];
    fw_result.dlt.fx = dlt.fx;
    fw_result.refined.fx = cam.fx;
    fw_result.refined.fy = cam.fy;
    fw_result.refined.cx = cam.cx;
    fw_result.refined.cy = cam.cy;
    fw_result.rms_px = rep.rms_px;
    if (st[0] || st[1] || st[2])
        return 1;
    return !(absd(cam.fx - 800) < 1e-6 && absd(cam.fy - 805) < 1e-6 &&
             absd(cam.cx - 320) < 1e-6 && absd(cam.cy - 240) < 1e-6);
}
