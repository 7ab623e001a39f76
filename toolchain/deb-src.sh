# Sourced by the scripts that need a Debian source package (cpputest-for-target.sh,
# qemu-plugin-build.sh). deb_src_setup WORK: a deb-src list derived at run time from this
# machine's apt sources, in WORK (a private directory), so that the repository names no package
# host and the system's sources stay untouched; fills the array apt_opts with the options that
# make apt-get use it, and runs apt-get update on it. Returns 1 when no apt source is found.
deb_src_setup() {
  local work=$1 found=0 f
  mkdir -p "$work/sources.list.d" "$work/lists/partial"
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -f "$f" ] || continue
    sed 's/^Types:.*/Types: deb-src/' "$f" >"$work/sources.list.d/$(basename "$f")"; found=1
  done
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
    [ -f "$f" ] || continue
    grep -E '^deb ' "$f" | sed 's/^deb /deb-src /' >"$work/sources.list.d/$(basename "$f" .list)-src.list" || true
    found=1
  done
  [ $found -eq 1 ] || return 1
  apt_opts=(-o Dir::Etc::SourceList=/dev/null -o "Dir::Etc::SourceParts=$work/sources.list.d"
            -o "Dir::State::Lists=$work/lists" -o APT::Sandbox::User=root)
  apt-get "${apt_opts[@]}" update -qq
}
