//! iceoryx2's errors in words a user can act on. iceoryx2 reports enum variants
//! (`UnableToDeliver`, `InsufficientPermissions`); lashsim says what happened and what to do.

/// Where iceoryx2 keeps a machine's shared-memory bus: its services, nodes and their ports.
pub const BUS_ROOT: &str = "/tmp/iceoryx2";

/// The sentence for an iceoryx2 error value, found by the variant's name. Wrapped errors
/// (`Service(InsufficientPermissions)`) are read from the innermost name that is known.
pub fn describe(e: &impl std::fmt::Debug) -> String {
    let raw = format!("{e:?}");
    let names: Vec<&str> = raw.split(|c: char| !c.is_ascii_alphanumeric()).filter(|w| !w.is_empty()).collect();
    for n in names.iter().rev() {
        if let Some(s) = sentence(n) {
            return s.to_string();
        }
    }
    format!("the shared-memory bus refused the request ({raw})")
}

pub(crate) fn sentence(variant: &str) -> Option<&'static str> {
    Some(match variant {
        "InsufficientPermissions" | "PermissionDenied" => {
            "permission denied: the shared-memory bus under /tmp/iceoryx2 (or this service in it) belongs to another \
             Unix user, and a user's runs are private to that user (files 0600, directories 0750); run as the user \
             that owns it, or ask them to stop their runs and remove /tmp/iceoryx2"
        }
        "InternalError" => {
            "the shared-memory bus failed inside iceoryx2; if /tmp/iceoryx2 belongs to another Unix user, this user \
             cannot use it (runs are private to the user that owns the bus)"
        }
        "UnableToDeliver" => "a subscriber could not be reached: it has gone, or its buffer stayed full",
        "ConnectionBrokenSinceSenderNoLongerExists" | "ConnectionBrokenSincePublisherNoLongerExists" => {
            "the publisher has gone"
        }
        "ExceedsMaxSupportedPublishers" => {
            "the service already has its one publisher: another process publishes there (a run with this id, or a \
             program the run did not start)"
        }
        "ExceedsMaxSupportedSubscribers" => {
            "the service already has every subscriber the run admits: a process the run did not start holds one of \
             its reliable subscriptions (monitors belong on the live copies, `lashsim/<run>/live/...`)"
        }
        "DoesNotSupportRequestedAmountOfPublishers"
        | "DoesNotSupportRequestedAmountOfSubscribers"
        | "DoesNotSupportRequestedMinBufferSize"
        | "DoesNotSupportRequestedMinHistorySize"
        | "DoesNotSupportRequestedMinSubscriberBorrowedSamples"
        | "DoesNotSupportRequestedAmountOfNodes"
        | "IncompatibleOverflowBehavior"
        | "IncompatibleAttributes" => {
            "the service exists with other settings than a run's: another program made it; stop that program or \
             choose another run id"
        }
        "IncompatibleTypes" | "IncompatibleMessagingPattern" => {
            "the service exists with another message type: another program (or another lashsim version) made it"
        }
        "ServiceInCorruptedState" | "HangsInCreation" => {
            "the service is damaged or half made (a process died while making it); `lashsim launch` cleans up after \
             dead processes: try again"
        }
        "IsBeingCreatedByAnotherInstance" => "another process is making the service at this moment: try again",
        "ExceedsMaxLoanedSamples" | "OutOfMemory" | "ExceedsMaxBorrowedSamples" => {
            "the bus has no room for another sample (a subscriber holds too many)"
        }
        "InvalidName" | "InvalidNodeName" | "InvalidServiceName" => "the name is not valid on the bus",
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::describe;

    #[derive(Debug)]
    #[allow(dead_code)]
    enum Inner {
        InsufficientPermissions,
    }
    #[derive(Debug)]
    #[allow(dead_code)]
    enum Outer {
        Service(Inner),
    }

    #[test]
    fn known_variants_become_sentences_and_unknown_ones_keep_their_text() {
        let s = describe(&Outer::Service(Inner::InsufficientPermissions));
        assert!(s.starts_with("permission denied"), "{s}");
        assert!(!s.contains("InsufficientPermissions"), "{s}");
        let u = describe(&"SomethingNew");
        assert!(u.contains("SomethingNew"), "{u}");
    }
}
