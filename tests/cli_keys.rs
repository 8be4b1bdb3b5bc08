//! `spinedose keys create | list | revoke` on a real data directory.

use std::process::Command;

fn keys(dir: &std::path::Path, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_spinedose"))
        .arg("keys")
        .arg("--data-dir")
        .arg(dir)
        .args(args)
        .output()
        .expect("spinedose runs")
}

#[tokio::test]
async fn create_prints_the_key_alone_and_revoke_disables_it() {
    let dir = tempfile::tempdir().unwrap();
    let out = keys(dir.path(), &["create", "--tenant", "acme"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8(out.stdout).unwrap();
    let key = stdout.trim_end_matches('\n');
    assert!(
        !key.contains(char::is_whitespace),
        "only the key on stdout: {stdout:?}"
    );
    assert!(key.starts_with("sd_") && key.len() == 3 + 64);

    let store = spinedose::config::StoreArgs::for_data_dir(dir.path().into())
        .open()
        .await
        .unwrap();
    assert_eq!(
        store.tenant_for_key(key).await.unwrap().as_deref(),
        Some("acme")
    );
    store.close().await;

    let list = String::from_utf8(keys(dir.path(), &["list"]).stdout).unwrap();
    let line = list
        .lines()
        .find(|l| l.contains("\tacme\t"))
        .expect("listed");
    assert!(!list.contains(key), "the list never shows a key");
    let id = line.split('\t').next().unwrap();
    assert!(keys(dir.path(), &["revoke", id]).status.success());
    assert!(
        !keys(dir.path(), &["revoke", id]).status.success(),
        "already revoked"
    );

    let store = spinedose::config::StoreArgs::for_data_dir(dir.path().into())
        .open()
        .await
        .unwrap();
    assert_eq!(store.tenant_for_key(key).await.unwrap(), None);
    // Both acts are in the tenant's audit trail, by the command line (no actor key), newest first.
    let (events, _) = store.list_audit("acme", None, 50).await.unwrap();
    let acts: Vec<_> = events
        .iter()
        .map(|e| {
            (
                e.action.as_str(),
                e.target_id.as_str(),
                e.actor_key_id.is_none(),
            )
        })
        .collect();
    assert_eq!(acts, [("key_revoked", id, true), ("key_created", id, true)]);
    store.close().await;
}
