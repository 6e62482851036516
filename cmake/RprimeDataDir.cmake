# The build tree's data folder, laid out like an install's, so a program
# run from the build tree finds its data the way an installed one does
# (posix::data_dir(): the first parent folder of the executable holding
# share/rprime):
#   <build>/share/rprime/plot.py   -> tools/plot.py
#   <build>/share/rprime/worlds    -> sim/worlds
#   <build>/share/rprime/robots    -> sim/robots
#   <build>/share/rprime/view      -> sim/view/web (the view's page)
# Links, so edits in the source tree are seen without a rebuild. No
# absolute source path is compiled into any binary.
set(_rprime_data ${PROJECT_BINARY_DIR}/share/rprime)
file(MAKE_DIRECTORY ${_rprime_data})
foreach(pair "tools/plot.py|plot.py" "sim/worlds|worlds" "sim/robots|robots" "sim/view/web|view")
  string(REPLACE "|" ";" parts "${pair}")
  list(GET parts 0 from)
  list(GET parts 1 to)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${from} ${_rprime_data}/${to} SYMBOLIC)
endforeach()
