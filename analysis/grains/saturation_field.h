#pragma once
// Paper section 2.1: the scan goes from RGB to HSV and the grains are told from the
// background by their saturation (dyed grains on white paper).
#include <opencv2/core.hpp>

namespace shearlab::grains {

// Saturation in [0, 1] (OpenCV's 8-bit HSV S / 255) of a BGR scan, smoothed by a Gaussian of
// `blur_sigma_px` (0: none) so that sensor noise does not speckle the mask.
cv::Mat1f saturation_field(const cv::Mat3b& bgr, double blur_sigma_px);

// The colour contrast to the paper, |BGR - paper| (Euclidean, 8-bit levels), smoothed by
// `blur_sigma_px`. An edge pixel showing a fraction a of a grain of colour G on paper P has
// colour (1 - a) P + a G, so its contrast is a |G - P|: linear in the covered fraction, and
// the grain's edge (a = 1/2) is where the contrast is half the grain's own. `paper` is the
// mean colour of the pixels where `background` is set.
cv::Mat1f paper_contrast_field(const cv::Mat3b& bgr, const cv::Mat1b& background,
                               double blur_sigma_px);

struct Threshold {
  double level = 0;            // saturation in [0, 1]; pixels above it are grain
  double background_mean = 0;  // mean saturation of the two classes Otsu separates
  double grain_mean = 0;
};

// Otsu's threshold on a 256-bin histogram of the field: the level that maximises the
// between-class variance.
Threshold otsu_threshold(const cv::Mat1f& field);

}  // namespace shearlab::grains
