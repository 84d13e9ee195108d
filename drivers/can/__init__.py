"""Master-side pieces of the CAN drive bus: PDO layout, channel opening, SDO bring-up (used by
`CanDriver`)."""
