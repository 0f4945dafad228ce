# The contour shear-warp variants project with the two-level shear-warp of accelerated/twolevel:
# whoever links the contour technique links those objects too.
set_property(GLOBAL APPEND PROPERTY FCV_LIBS_OF_contour fcv_accelerated_twolevel)
