# The volume application (volume_app.cpp) renders each object with the two-level reference ray
# caster: the sdof reference links the twolevel library, and the sdof tests get its objects too
# (an object library's objects reach only the targets that link it directly).
target_link_libraries(fcv_reference_sdof PUBLIC fcv_reference_twolevel)
set_property(GLOBAL APPEND PROPERTY FCV_LIBS_OF_sdof fcv_reference_twolevel)
