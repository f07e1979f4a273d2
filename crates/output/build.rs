//! Records the git commit the binary was built from (for run manifests), or "unknown" outside a git checkout.
//!
//! Cargo re-runs this script when the commit can have changed: when HEAD, the branch it points to, the packed
//! refs or the index change. Their paths come from git itself (`git rev-parse --git-path`), so that they are right
//! in a linked worktree too, where `.git` is a file and the refs live in the main repository.

fn git(args: &[&str]) -> Option<String> {
    std::process::Command::new("git")
        .args(args)
        .output()
        .ok()
        .filter(|o| o.status.success())
        .and_then(|o| String::from_utf8(o.stdout).ok())
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
}

fn main() {
    let commit = git(&["rev-parse", "HEAD"]).unwrap_or_else(|| "unknown".to_string());
    let dirty = std::process::Command::new("git")
        .args(["status", "--porcelain", "--untracked-files=no"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .is_some_and(|o| !o.stdout.is_empty());
    println!("cargo:rustc-env=RESILIENT_GIT_COMMIT={commit}{}", if dirty { "-dirty" } else { "" });
    let mut watched = vec!["HEAD".to_string(), "index".to_string(), "packed-refs".to_string()];
    if let Some(branch) = git(&["symbolic-ref", "-q", "HEAD"]) {
        watched.push(branch);
    }
    let mut any = false;
    for name in &watched {
        if let Some(path) = git(&["rev-parse", "--path-format=absolute", "--git-path", name])
            && std::path::Path::new(&path).exists()
        {
            println!("cargo:rerun-if-changed={path}");
            any = true;
        }
    }
    if !any {
        // Not a git checkout: the commit stays "unknown"; re-run only when this script changes.
        println!("cargo:rerun-if-changed=build.rs");
    }
}
