# The contour reference is the two-level ray caster (reference/twolevel/) with contour defaults:
# whoever links the contour technique links the twolevel objects too.
set_property(GLOBAL APPEND PROPERTY FCV_LIBS_OF_contour fcv_reference_twolevel)
