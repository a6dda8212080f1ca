//! Fuzzes `stow merge` and the sweep CSV reader behind it: any bytes, cut at `\x00` bytes
//! into up to four shards, merged (with the shards in both orders), and the reliability
//! read from the first. Neither may panic, hang or allocate without bound (a corrupted
//! variant number, a huge study size); a successful merge must merge again to itself.
#![no_main]

use libfuzzer_sys::fuzz_target;
use stow::study::table::{merge, reliability};

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let shards: Vec<(String, String)> =
        text.split('\0').take(4).enumerate().map(|(i, part)| (format!("shard{i}.csv"), part.to_string())).collect();
    let _ = reliability("shard0.csv", &shards[0].1);
    let merged = merge(&shards);
    let mut reversed = shards.clone();
    reversed.reverse();
    let other = merge(&reversed);
    if let (Ok((a, _)), Ok((b, _))) = (&merged, &other) {
        assert_eq!(a, b, "the order of the shards changed the merge");
        let again = merge(&[("merged.csv".to_string(), a.clone())]).expect("a merge merges again");
        assert_eq!(&again.0, a);
    }
});
