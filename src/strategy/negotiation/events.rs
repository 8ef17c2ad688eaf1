//! The trading's own trace events (MODEL M8.4, M8.6): posts, readiness, offers and their
//! answers, bids, awards and abandons, as [`Event::Protocol`]s. Their kinds and fields are
//! the trace's spelling (`Offer(hunter: 0, gatherer: 4, task: 3, share: 0.5)`), so traces
//! read the same as when the world declared them; the world names none of them.

use crate::world::trace::{Datum, Event, Naming, ProtocolEvent};

/// An event of kind `kind` with these fields (the first, the agent it is about).
fn event<const N: usize>(
    kind: &'static str,
    names: &'static [&'static str; N],
    values: [Datum; N],
) -> Event {
    let mut all = [Datum::Id(0); ProtocolEvent::MAX_FIELDS];
    all[..N].copy_from_slice(&values);
    Event::Protocol(ProtocolEvent {
        kind,
        names,
        values: all,
        words,
    })
}

/// A hunter posted a task with its prices p1, p2, p3.
pub(super) fn post(hunter: u32, task: u32, prices: [f64; 3]) -> Event {
    use Datum::*;
    event(
        "Post",
        &["hunter", "task", "prices"],
        [Id(hunter), Id(task), Amounts(prices)],
    )
}

/// A gatherer signalled readiness for a posted task.
pub(super) fn ready(gatherer: u32, task: u32) -> Event {
    event(
        "Ready",
        &["gatherer", "task"],
        [Datum::Id(gatherer), Datum::Id(task)],
    )
}

/// A hunter offered a gatherer the share `share` of I_ex.
pub(super) fn offer(hunter: u32, gatherer: u32, task: u32, share: f64) -> Event {
    use Datum::*;
    event(
        "Offer",
        &["hunter", "gatherer", "task", "share"],
        [Id(hunter), Id(gatherer), Id(task), Amount(share)],
    )
}

/// The gatherer accepted the offer: the task joins its queue.
pub(super) fn accept(gatherer: u32, task: u32, share: f64) -> Event {
    use Datum::*;
    event(
        "Accept",
        &["gatherer", "task", "share"],
        [Id(gatherer), Id(task), Amount(share)],
    )
}

/// The gatherer refused the offer.
pub(super) fn refuse(gatherer: u32, task: u32) -> Event {
    event(
        "Refuse",
        &["gatherer", "task"],
        [Datum::Id(gatherer), Datum::Id(task)],
    )
}

/// A gatherer's bid in an auction (the share it leaves the hunter).
pub(super) fn bid(gatherer: u32, task: u32, bid: f64) -> Event {
    use Datum::*;
    event(
        "Bid",
        &["gatherer", "task", "bid"],
        [Id(gatherer), Id(task), Amount(bid)],
    )
}

/// The hunter took the highest bid: the task joins the winner's queue.
pub(super) fn award(hunter: u32, gatherer: u32, task: u32, bid: f64) -> Event {
    use Datum::*;
    event(
        "Award",
        &["hunter", "gatherer", "task", "bid"],
        [Id(hunter), Id(gatherer), Id(task), Amount(bid)],
    )
}

/// The hunter gave the task up (it could not price it, or waited too long); the task is
/// undetected again for the other hunters.
pub(super) fn abandon(hunter: u32, task: u32) -> Event {
    event(
        "Abandon",
        &["hunter", "task"],
        [Datum::Id(hunter), Datum::Id(task)],
    )
}

/// The events above in words, for replays.
fn words(e: &ProtocolEvent, n: &Naming<'_>) -> String {
    let who = |field| (n.agent)(e.id(field));
    let task = e.id("task");
    match e.kind {
        "Post" => format!("{} posts task {task}", who("hunter")),
        "Ready" => format!("{} is ready for task {task}", who("gatherer")),
        "Offer" => format!(
            "{} offers {} {} for task {task}",
            who("hunter"),
            who("gatherer"),
            (n.amount)(e.amount("share"))
        ),
        "Accept" => format!("{} accepts task {task}", who("gatherer")),
        "Refuse" => format!("{} refuses task {task}", who("gatherer")),
        "Bid" => format!(
            "{} bids {} for task {task}",
            who("gatherer"),
            (n.amount)(e.amount("bid"))
        ),
        "Award" => format!(
            "{} awards task {task} to {}",
            who("hunter"),
            who("gatherer")
        ),
        "Abandon" => format!("{} abandons task {task}", who("hunter")),
        other => format!("{} {other}", who(e.names[0])),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trading_events_are_written_as_the_world_once_declared_them() {
        // Golden traces hold these lines; a protocol event must keep the variant spelling.
        let line = |e: &Event| ron::to_string(e).unwrap();
        assert_eq!(
            line(&offer(0, 4, 3, 0.5)),
            "Offer(hunter:0,gatherer:4,task:3,share:0.5)"
        );
        assert_eq!(
            line(&post(1, 2, [10.0, 20.5, 30.0])),
            "Post(hunter:1,task:2,prices:(10.0,20.5,30.0))"
        );
        assert_eq!(line(&refuse(5, 6)), "Refuse(gatherer:5,task:6)");
        assert_eq!(offer(0, 4, 3, 0.5).agent(), Some(0));
        assert_eq!(ready(7, 1).agent(), Some(7));
        assert_eq!(award(2, 4, 3, 0.25).kind(), "Award");
    }

    #[test]
    fn replays_describe_trading_events_in_words() {
        let agent = |a: u32| format!("A{a}");
        let amount = |x: f64| format!("{x}");
        let naming = Naming {
            agent: &agent,
            amount: &amount,
        };
        let Event::Protocol(p) = offer(0, 4, 3, 0.5) else {
            panic!("a protocol event")
        };
        assert_eq!((p.words)(&p, &naming), "A0 offers A4 0.5 for task 3");
        let Event::Protocol(p) = abandon(1, 9) else {
            panic!("a protocol event")
        };
        assert_eq!((p.words)(&p, &naming), "A1 abandons task 9");
    }
}
