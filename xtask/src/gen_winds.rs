//! `cargo xtask gen-winds` (being filled in by the winds work).
pub fn run(_args: &[String]) -> anyhow::Result<()> {
    anyhow::bail!("gen-winds is being written")
}
