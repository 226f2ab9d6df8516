//! The registry of temporaries in flight (what Ctrl-C removes).

use glint_core::encode::temporaries::{remove_all, Temporary};

#[test]
fn remove_all_deletes_registered_temporaries_and_commit_unregisters() {
    let dir = tempfile::tempdir().unwrap();
    let folder = dir.path().join(".bundle.tmp-1");
    let file = dir.path().join(".out.exr.1.tmp");
    let committed = dir.path().join(".done.tmp");
    let _f = Temporary::new(&folder);
    let _g = Temporary::new(&file);
    let c = Temporary::new(&committed);
    std::fs::create_dir(&folder).unwrap();
    std::fs::write(folder.join("specular.ktx2"), b"partial").unwrap();
    std::fs::write(&file, b"partial").unwrap();
    std::fs::write(&committed, b"whole").unwrap();
    let done = dir.path().join("done");
    c.commit(|tmp| std::fs::rename(tmp, &done)).unwrap();
    // A dropped registration is forgotten, not deleted.
    let kept = dir.path().join(".kept.tmp");
    std::fs::write(&kept, b"x").unwrap();
    drop(Temporary::new(&kept));
    drop(remove_all());
    assert!(!folder.exists() && !file.exists());
    assert_eq!(std::fs::read(&done).unwrap(), b"whole");
    assert!(kept.exists());
}
