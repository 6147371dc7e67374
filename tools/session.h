/* session.h: the short session that opens `dltcal --help`, dltcal(1) and the
 * README (tests/run_examples.sh checks that the three agree). */
#ifndef DLTCAL_SESSION_H
#define DLTCAL_SESSION_H
#define DLTCAL_SESSION \
    "A session (make demo renders these files into build/demo):\n" \
    "  $ dltcal detect build/demo/cam*.pgm > detections.vnl\n" \
    "  $ dltcal calibrate --target build/demo/rig.vnl detections.vnl --outdir models\n" \
    "  $ dltcal project models/cam0.cameramodel build/demo/rig.vnl\n"
#endif
