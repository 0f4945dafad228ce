# The report generator's Python unit tests (reports/tests): Pareto front, exponent fit, formatters,
# metrics read from records, a toy technique's whole report, the output folder's replacement.
# Debian's interpreter, which has python3-matplotlib (TOOLCHAIN.md).
set(FCV_REPORT_PYTHON /usr/bin/python3 CACHE FILEPATH "Python interpreter with matplotlib for the report tests")
add_test(NAME reports.unit
         COMMAND ${FCV_REPORT_PYTHON} -m unittest discover -s tests -t .
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(reports.unit PROPERTIES
                     LABELS reports
                     ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
